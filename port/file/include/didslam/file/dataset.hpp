// Recorded datasets: the layouts users have (SPEC §12), auto-detected.
//
// openDataset(dir) looks, in this order, for:
// - EuRoC ASL: <dir>/mav0/cam0/data.csv (or <dir>/cam0/data.csv when dir is
//   the mav0 folder itself). data.csv lines are `timestamp_ns,filename`
//   (the '#timestamp [ns],filename' header is a comment), frames are
//   cam0/data/<filename>. cam0/sensor.yaml, when present, gives the
//   calibration: `resolution: [w, h]`, `intrinsics: [fu, fv, cu, cv]`,
//   `camera_model: pinhole`, `distortion_model: radial-tangential` with
//   `distortion_coefficients: [k1, k2, p1, p2]` (a fifth value is k3), and
//   T_BS (`data:` 16 numbers, row-major, camera-to-body). Ground truth from
//   mav0/state_groundtruth_estimate0/data.csv (`timestamp_ns, p_RS_R x y z,
//   q_RS w x y z, ...`) is the pose of the body S in the world R; it is
//   turned into the camera's pose T_WC = T_RS * T_BS (T_BS from sensor.yaml,
//   identity with a note when sensor.yaml has none).
// - TUM RGB-D: <dir>/rgb.txt (`timestamp filename` a line, file relative to
//   dir), with <dir>/groundtruth.txt (TUM trajectory, tum_trajectory.hpp)
//   as ground truth when present.
// - Plain: image files directly in dir (names ending .pgm, .png, .jpg or
//   .jpeg, any case; hidden files ignored), in natural order (runs of digits
//   compare as numbers: frame2 < frame10). Times from <dir>/times.txt when
//   present — one time in seconds a line, '#' comments, the i-th time for
//   the i-th frame — else t_i = i / fps. More times than frames is an error;
//   fewer (a recording killed between writing a frame and its time) leaves
//   the frames without a time out of the index, counted in
//   frames_without_time, with a note. No time at all is an error.
// For TUM and plain folders, <dir>/calibration.txt (calibration_file.hpp),
// when present, gives the calibration.
//
// Frame time stamps out of order: a frame whose time is not after the
// previous kept frame's is dropped from the index and counted
// (dropped_out_of_order; the first such line in first_dropped). It is not an
// error: the rest of the sequence is usable. Ground-truth files out of order
// are errors (see tum_trajectory.hpp). A missing frame file is not detected
// here: FileSequence reports it as a bad frame when it gets there.
//
// Every error is one line naming the file (and line) and the reason; on
// error *out is unchanged.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/file/tum_trajectory.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace didslam::file {

enum class DatasetLayout : std::uint8_t { kTum, kEuroc, kPlain };
/// "TUM", "EuRoC" or "plain"; never null.
const char* toString(DatasetLayout layout);

/// A list of frames with their times, as the index files give them.
/// Invariant: paths, times and times_ns have one size; times increase
/// strictly.
struct FrameList {
  std::vector<std::string> paths;       ///< as joined to the folder given
  std::vector<double> times;            ///< seconds
  std::vector<std::int64_t> times_ns;   ///< the same, exact where the file gave decimals
  int dropped_out_of_order = 0;         ///< frames dropped: time not after the previous
  std::string first_dropped;            ///< "file:line: ..." of the first drop, or empty
};

struct DatasetIndex {
  DatasetLayout layout = DatasetLayout::kPlain;
  std::string root;                       ///< the folder given to openDataset
  std::vector<std::string> frame_paths;   ///< in time order
  std::vector<double> frame_times;        ///< seconds, strictly increasing
  std::vector<std::int64_t> frame_times_ns;  ///< the same in nanoseconds
  bool has_calibration = false;
  CameraIntrinsics<double> calibration;   ///< valid when has_calibration
  std::string calibration_source;         ///< the file it came from, or empty
  std::vector<TimedPose> ground_truth;    ///< camera-to-world, empty if none
  std::string ground_truth_source;        ///< the file it came from, or empty
  bool times_from_fps = false;            ///< plain folder without times.txt
  int frames_without_time = 0;            ///< plain folder: frames past times.txt's last line
  int dropped_out_of_order = 0;           ///< see the file comment
  std::string first_dropped;
  std::vector<std::string> notes;         ///< one-line remarks (e.g. "no T_BS: identity")
};

/// Indexes `dir`. fps (> 0) gives the times of a plain folder without
/// times.txt; it is ignored otherwise (0 is then fine). kNotFound: no such
/// folder, or no frames in it; kBadData: an index, calibration or ground-truth
/// file that is unreadable or malformed; kInvalidArgument: a plain folder
/// without times.txt and fps not > 0, or a null `out`.
Status openDataset(const std::string& dir, double fps, DatasetIndex* out, std::string* error);

// ---- Memory forms of the index parsers (the fuzzers call these). `name`
// starts the error messages; `base` is joined in front of each frame file
// ("base/file"; nothing when base is empty). Each leaves *out unchanged on
// error.

/// TUM rgb.txt: `timestamp filename` a line.
Status parseTumFrameList(std::string_view text, const std::string& name, const std::string& base,
                         FrameList* out, std::string* error);
/// EuRoC cam0/data.csv: `timestamp_ns,filename` a line.
Status parseEurocFrameList(std::string_view text, const std::string& name, const std::string& base,
                           FrameList* out, std::string* error);
/// A plain folder's times.txt for at most `frame_count` frames: one time a
/// line, in frame order. More times than frames, or none, is an error.
/// Times out of order are not judged here (the frame list is).
Status parseTimesFile(std::string_view text, const std::string& name, std::size_t frame_count,
                      std::vector<double>* times, std::vector<std::int64_t>* times_ns, std::string* error);

/// EuRoC sensor.yaml of a camera: its intrinsics and T_BS (camera-to-body;
/// *has_T_BS false and *T_BS identity when the file has none).
Status parseEurocSensorYaml(std::string_view text, const std::string& name, CameraIntrinsics<double>* out,
                            Pose<double>* T_BS, bool* has_T_BS, std::string* error);
/// EuRoC state_groundtruth_estimate0/data.csv: body poses T_RS (at least the
/// 8 leading columns `t_ns, px, py, pz, qw, qx, qy, qz`), t in seconds.
/// Times must increase strictly.
Status parseEurocGroundTruth(std::string_view text, const std::string& name, std::vector<TimedPose>* out,
                             std::string* error);

/// Natural order of file names: runs of digits compare by value ("2" < "10"),
/// the rest byte by byte. True when a sorts before b.
bool naturalLess(std::string_view a, std::string_view b);

}  // namespace didslam::file
