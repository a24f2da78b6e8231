// The files `didslam run` writes into --out (issue 5): trajectory.tum
// (SPEC §10), frames.csv, summary.txt, trajectory.svg and, for the built-in
// synthetic sequence, groundtruth.tum.
//
// trajectory.tum and frames.csv are written row by row and flushed after each
// row, so a run that is interrupted (Ctrl-C, a killed process) leaves valid
// files of the frames done; summary.txt and trajectory.svg are written at the
// end.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <didslam/engine.hpp>

#include "trajectory_metrics.hpp"

namespace didslam::tool {

/// The columns of frames.csv, one row a frame (a refused or skipped frame
/// too, with its status).
struct FrameRow {
  long index = 0;          ///< frames acquired from the source, from 0
  double t = 0;            ///< seconds (the source's time stamp)
  const char* status = "";  ///< toString(Status) of the frame, or of the acquire
  const char* state = "";   ///< toString(TrackingState), empty when not processed
  int predicted = 0, searched = 0, matched = 0, rejected = 0, features = 0, candidates = 0;
  int initialised = 0, removed = 0;
  long long evaluated = 0;  ///< validator hypotheses (HOHCT) or nodes (JCBB)
  StageTimes times;
  float search_sigma_px = 0;  ///< FrameResult::search_sigma_px
  int unsupported = 0;        ///< 1: the update was not applied (FrameResult::unsupported)
  int reloc_pairs = 0, reloc_inliers = 0;  ///< a lost engine's relocalisation attempt
  int widened = 0;  ///< 1: searched again with the prediction widened
};

class RunOutputs {
 public:
  RunOutputs() = default;
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;
  ~RunOutputs();

  /// Creates `dir` (and its parents) if needed and opens trajectory.tum and
  /// frames.csv there, truncating old ones. False with *error naming the
  /// path that could not be created or opened.
  bool open(const std::string& dir, std::string* error);

  const std::string& dir() const { return dir_; }
  std::string path(const char* name) const { return dir_ + "/" + name; }

  /// Appends one pose line (t tx ty tz qx qy qz qw) and flushes.
  bool writePose(const StampedPose& pose);
  /// A frame whose pose is not a measurement (the engine is lost): a
  /// comment line "# lost t" in trajectory.tum, which readers skip.
  bool writeLost(double t);
  /// Appends one frames.csv row and flushes.
  bool writeFrame(const FrameRow& row);

  /// A whole TUM file (groundtruth.tum of the synthetic sequence).
  bool writeTum(const char* name, const std::vector<StampedPose>& poses, std::string* error) const;
  /// A text file in dir (summary.txt).
  bool writeText(const char* name, const std::string& text, std::string* error) const;

  /// Closes the row files; false if any row write failed (disk full …).
  bool close(std::string* error);

 private:
  std::string dir_;
  std::FILE* tum_ = nullptr;
  std::FILE* csv_ = nullptr;
  bool write_failed_ = false;
};

/// One TUM line (no newline): "t tx ty tz qx qy qz qw", 9 decimals of
/// seconds and metres.
std::string formatTumLine(const StampedPose& pose);

}  // namespace didslam::tool
