// The output files of `didslam run` (run_outputs.hpp).
#include "run_outputs.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace didslam::tool {

namespace {

const char kCsvHeader[] =
    "frame,time_s,status,state,predicted,matched,rejected,features,candidates,initialised,"
    "removed,evaluated,prediction_us,measurement_us,search_us,validation_us,update_us,"
    "detection_us,promotion_us,total_us,searched,search_sigma_px,unsupported,reloc_pairs,"
    "reloc_inliers,widened\n";

std::FILE* openForWriting(const std::string& path, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) *error = path + ": cannot write: " + std::strerror(errno);
  return f;
}

}  // namespace

std::string formatTumLine(const StampedPose& p) {
  char line[256];
  std::snprintf(line, sizeof line, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f", p.t, p.r_WC.x(),
                p.r_WC.y(), p.r_WC.z(), p.q_WC.x(), p.q_WC.y(), p.q_WC.z(), p.q_WC.w());
  return line;
}

RunOutputs::~RunOutputs() {
  std::string ignored;
  static_cast<void>(close(&ignored));
}

bool RunOutputs::open(const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    *error = dir + ": cannot create the output folder" + (ec ? ": " + ec.message() : "");
    return false;
  }
  dir_ = dir;
  tum_ = openForWriting(path("trajectory.tum"), error);
  if (!tum_) return false;
  csv_ = openForWriting(path("frames.csv"), error);
  if (!csv_) return false;
  std::fputs("# didslam trajectory: t tx ty tz qx qy qz qw (camera-to-world, SPEC §10)\n", tum_);
  std::fputs(kCsvHeader, csv_);
  write_failed_ = std::fflush(tum_) != 0 || std::fflush(csv_) != 0;
  return !write_failed_;
}

bool RunOutputs::writePose(const StampedPose& pose) {
  if (!tum_) return false;
  const std::string line = formatTumLine(pose);
  const bool ok = std::fprintf(tum_, "%s\n", line.c_str()) > 0 && std::fflush(tum_) == 0;
  write_failed_ = write_failed_ || !ok;
  return ok;
}

bool RunOutputs::writeLost(double t) {
  if (!tum_) return false;
  const bool ok = std::fprintf(tum_, "# lost %.9f\n", t) > 0 && std::fflush(tum_) == 0;
  write_failed_ = write_failed_ || !ok;
  return ok;
}

bool RunOutputs::writeFrame(const FrameRow& r) {
  if (!csv_) return false;
  const StageTimes& s = r.times;
  const bool ok =
      std::fprintf(csv_, "%ld,%.9f,%s,%s,%d,%d,%d,%d,%d,%d,%d,%lld,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%d,%.2f,%d,%d,%d,%d\n",
                   r.index, r.t, r.status, r.state, r.predicted, r.matched, r.rejected, r.features,
                   r.candidates, r.initialised, r.removed, r.evaluated, s.prediction_us,
                   s.measurement_us, s.search_us, s.validation_us, s.update_us, s.detection_us,
                   s.promotion_us, s.total_us, r.searched, double(r.search_sigma_px), r.unsupported,
                   r.reloc_pairs, r.reloc_inliers, r.widened) > 0 &&
      std::fflush(csv_) == 0;
  write_failed_ = write_failed_ || !ok;
  return ok;
}

bool RunOutputs::writeTum(const char* name, const std::vector<StampedPose>& poses,
                          std::string* error) const {
  std::string text = "# t tx ty tz qx qy qz qw (camera-to-world)\n";
  for (const StampedPose& p : poses) text += formatTumLine(p) + "\n";
  return writeText(name, text, error);
}

bool RunOutputs::writeText(const char* name, const std::string& text, std::string* error) const {
  const std::string p = path(name);
  std::FILE* f = openForWriting(p, error);
  if (!f) return false;
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    *error = p + ": write failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool RunOutputs::close(std::string* error) {
  bool ok = !write_failed_;
  for (std::FILE** f : {&tum_, &csv_}) {
    if (*f && std::fclose(*f) != 0) ok = false;
    *f = nullptr;
  }
  if (!ok) *error = dir_ + ": writing trajectory.tum or frames.csv failed (disk full?)";
  return ok;
}

}  // namespace didslam::tool
