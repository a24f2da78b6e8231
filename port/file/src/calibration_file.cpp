// Calibration files (calibration_file.hpp).
#include <didslam/file/calibration_file.hpp>

#include <cmath>

#include "read_file.hpp"
#include "text_fields.hpp"

namespace didslam::file {

namespace {
constexpr int kFields = 12;  // the twelfth, readout_s, may be left out (a global shutter)
constexpr int kRequired = 11;
const char* const kFieldName[kFields] = {"width", "height", "fx", "fy", "cx", "cy",
                                         "k1", "k2", "p1", "p2", "k3", "readout_s"};
}  // namespace

Status parseCalibration(std::string_view text, const std::string& name, CameraIntrinsics<double>* out,
                        std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  int data_line = 0;
  double v[kFields] = {};
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    if (data_line != 0) {
      *err = detail::lineError(name, number, "a second calibration line (the first is line " +
                                                 std::to_string(data_line) + "); one camera a file");
      return Status::kBadData;
    }
    std::string_view f[kFields + 1];
    const int n = detail::splitFields(line, false, f, kFields + 1);
    if (n != kRequired && n != kFields) {
      *err = detail::lineError(name, number, std::to_string(n) + " fields, expected 11 or 12: "
                                             "width height fx fy cx cy k1 k2 p1 p2 k3 [readout_s]");
      return Status::kBadData;
    }
    for (int i = 0; i < n; ++i) {
      if (!detail::parseDouble(f[i], &v[i]) || !std::isfinite(v[i])) {
        *err = detail::lineError(name, number, std::string(kFieldName[i]) + " " + detail::quoted(f[i]) +
                                                   " is not a finite number");
        return Status::kBadData;
      }
    }
    for (int i = 0; i < 2; ++i) {
      if (v[i] != std::floor(v[i]) || v[i] < 1 || v[i] > 32767) {
        *err = detail::lineError(name, number, std::string(kFieldName[i]) + " " + detail::quoted(f[i]) +
                                                   " is not an integer in 1..32767");
        return Status::kBadData;
      }
    }
    for (int i = 2; i < 4; ++i) {
      if (!(v[i] > 0)) {
        *err = detail::lineError(name, number, std::string(kFieldName[i]) + " " + detail::quoted(f[i]) +
                                                   " must be > 0");
        return Status::kBadData;
      }
    }
    if (n == kFields && !(v[11] >= 0 && v[11] <= 1)) {
      *err = detail::lineError(name, number, "readout_s " + detail::quoted(f[11]) +
                                                 " is not a time from 0 to 1 s");
      return Status::kBadData;
    }
    data_line = number;
  }
  if (data_line == 0) {
    *err = detail::fileError(name, "no calibration line (width height fx fy cx cy k1 k2 p1 p2 k3 [readout_s])");
    return Status::kBadData;
  }
  CameraIntrinsics<double> k;
  k.width = int(v[0]);
  k.height = int(v[1]);
  k.fx = v[2];
  k.fy = v[3];
  k.cx = v[4];
  k.cy = v[5];
  k.k1 = v[6];
  k.k2 = v[7];
  k.p1 = v[8];
  k.p2 = v[9];
  k.k3 = v[10];
  k.readout_s = v[11];  // 0 when left out
  *out = k;
  return Status::kOk;
}

Status readCalibrationFile(const std::string& path, CameraIntrinsics<double>* out, std::string* error) {
  return detail::readThenParse(path, out, error, parseCalibration);
}

}  // namespace didslam::file
