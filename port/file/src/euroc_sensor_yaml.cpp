// EuRoC ASL camera sensor.yaml (dataset.hpp). Only the subset EuRoC writes
// is read, line by line, without a YAML library: `key: value` lines, lists
// in brackets that may span lines, '#' comments. The `data:` list that
// follows a `T_BS:` line is T_BS; other nested blocks are ignored.
#include <didslam/file/dataset.hpp>

#include <Eigen/Geometry>

#include <cmath>

#include "text_fields.hpp"

namespace didslam::file {
namespace {

constexpr int kMaxList = 16;

struct ListValue {
  double v[kMaxList];
  int n = -1;  // -1: key absent
  int line = 0;
};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Reads a bracketed list starting in `first` (the text after "key:"),
// continuing over further lines until ']'. False with *reason on a
// malformed list.
bool readList(std::string_view first, detail::LineReader* lines, ListValue* out, std::string* reason) {
  std::string text(trimmed(first));
  if (text.empty() || text[0] != '[') {
    *reason = "expected a list in brackets";
    return false;
  }
  std::string_view more;
  int number = 0;
  // A list longer than a few lines is not one of EuRoC's.
  for (int extra = 0; text.find(']') == std::string::npos; ++extra) {
    // A key line ("name: ...") ends the list's lines: its ']' is missing.
    if (extra > 32 || !lines->next(&more, &number) || more.find(':') != std::string_view::npos) {
      *reason = "list without its closing ']'";
      return false;
    }
    text += ' ';
    text += more;
  }
  const std::size_t close = text.find(']');
  if (!trimmed(std::string_view(text).substr(close + 1)).empty()) {
    *reason = "text after the list's ']'";
    return false;
  }
  std::string_view inner = std::string_view(text).substr(1, close - 1);
  if (trimmed(inner).empty()) {
    out->n = 0;
    return true;
  }
  std::string_view f[kMaxList];
  const int n = detail::splitFields(inner, true, f, kMaxList);
  if (n > kMaxList) {
    *reason = "list of " + std::to_string(n) + " values, at most 16 expected";
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!detail::parseDouble(f[i], &out->v[i]) || !std::isfinite(out->v[i])) {
      *reason = "list value " + detail::quoted(f[i]) + " is not a finite number";
      return false;
    }
  }
  out->n = n;
  return true;
}

}  // namespace

Status parseEurocSensorYaml(std::string_view text, const std::string& name, CameraIntrinsics<double>* out,
                            Pose<double>* T_BS, bool* has_T_BS, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr || T_BS == nullptr || has_T_BS == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  ListValue resolution, intrinsics, distortion, tbs;
  std::string camera_model, distortion_model;
  int camera_model_line = 0, distortion_model_line = 0;
  bool in_tbs = false;
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;  // not a key line (YAML "---", "%YAML:1.0")
    const std::string_view key = trimmed(line.substr(0, colon));
    const std::string_view value = trimmed(line.substr(colon + 1));
    ListValue* list = nullptr;
    if (key == "T_BS") {
      in_tbs = true;
    } else if (key == "data" && in_tbs) {
      list = &tbs;
      in_tbs = false;
    } else if (key == "resolution") {
      list = &resolution;
    } else if (key == "intrinsics") {
      list = &intrinsics;
    } else if (key == "distortion_coefficients") {
      list = &distortion;
    } else if (key == "camera_model") {
      camera_model = std::string(value);
      camera_model_line = number;
    } else if (key == "distortion_model") {
      distortion_model = std::string(value);
      distortion_model_line = number;
    }
    if (list != nullptr) {
      std::string reason;
      list->line = number;
      if (!readList(value, &lines, list, &reason)) {
        *err = detail::lineError(name, number, std::string(key) + ": " + reason);
        return Status::kBadData;
      }
    }
  }
  if (!camera_model.empty() && camera_model != "pinhole") {
    *err = detail::lineError(name, camera_model_line, "camera_model " + detail::quoted(camera_model) +
                                                          " is not supported (pinhole only)");
    return Status::kBadData;
  }
  if (!distortion_model.empty() && distortion_model != "radial-tangential" && distortion_model != "radtan") {
    *err = detail::lineError(name, distortion_model_line, "distortion_model " + detail::quoted(distortion_model) +
                                                              " is not supported (radial-tangential only)");
    return Status::kBadData;
  }
  if (resolution.n < 0 || intrinsics.n < 0) {
    *err = detail::fileError(name, std::string("no ") + (resolution.n < 0 ? "resolution" : "intrinsics") +
                                       " list: not a camera sensor.yaml");
    return Status::kBadData;
  }
  if (resolution.n != 2 || resolution.v[0] != std::floor(resolution.v[0]) ||
      resolution.v[1] != std::floor(resolution.v[1]) || resolution.v[0] < 1 || resolution.v[1] < 1 ||
      resolution.v[0] > 32767 || resolution.v[1] > 32767) {
    *err = detail::lineError(name, resolution.line, "resolution must be [width, height], integers in 1..32767");
    return Status::kBadData;
  }
  if (intrinsics.n != 4 || !(intrinsics.v[0] > 0) || !(intrinsics.v[1] > 0)) {
    *err = detail::lineError(name, intrinsics.line, "intrinsics must be [fu, fv, cu, cv] with fu, fv > 0");
    return Status::kBadData;
  }
  if (distortion.n >= 0 && distortion.n != 4 && distortion.n != 5) {
    *err = detail::lineError(name, distortion.line, "distortion_coefficients must be [k1, k2, p1, p2] (or with k3)");
    return Status::kBadData;
  }
  Pose<double> pose;
  if (tbs.n >= 0) {
    if (tbs.n != 16) {
      *err = detail::lineError(name, tbs.line, "T_BS data has " + std::to_string(tbs.n) + " values, expected 16");
      return Status::kBadData;
    }
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = tbs.v[4 * r + c];
    const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orthogonality < 1e-3) || !(R.determinant() > 0) || tbs.v[12] != 0 || tbs.v[13] != 0 ||
        tbs.v[14] != 0 || tbs.v[15] != 1) {
      *err = detail::lineError(name, tbs.line, "T_BS is not a rigid transform (rotation not orthonormal, or last "
                                               "row not 0 0 0 1)");
      return Status::kBadData;
    }
    const Eigen::Quaterniond q(R);
    pose.r_WC = Vec3<double>(tbs.v[3], tbs.v[7], tbs.v[11]);
    pose.q_WC = Quat<double>(q.w(), q.x(), q.y(), q.z()).normalized();
  }
  CameraIntrinsics<double> k;
  k.width = int(resolution.v[0]);
  k.height = int(resolution.v[1]);
  k.fx = intrinsics.v[0];
  k.fy = intrinsics.v[1];
  k.cx = intrinsics.v[2];
  k.cy = intrinsics.v[3];
  if (distortion.n >= 4) {
    k.k1 = distortion.v[0];
    k.k2 = distortion.v[1];
    k.p1 = distortion.v[2];
    k.p2 = distortion.v[3];
    if (distortion.n == 5) k.k3 = distortion.v[4];
  }
  *out = k;
  *T_BS = pose;
  *has_T_BS = tbs.n >= 0;
  return Status::kOk;
}

}  // namespace didslam::file
