// Reference-point files (reference_points_file.hpp, SPEC §9).
#include <didslam/file/reference_points_file.hpp>

#include <cmath>

#include "read_file.hpp"
#include "text_fields.hpp"

namespace didslam::file {

namespace {
const char* const kFieldName[5] = {"X", "Y", "Z", "u", "v"};
}  // namespace

Status parseReferencePoints(std::string_view text, const std::string& name,
                            std::vector<ReferencePoint<double>>* out, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  std::vector<ReferencePoint<double>> points;
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    std::string_view f[5];
    const int n = detail::splitFields(line, false, f, 5);
    if (n != 5) {
      *err = detail::lineError(name, number, std::to_string(n) + " fields, expected 5: X Y Z u v");
      return Status::kBadData;
    }
    double v[5];
    for (int i = 0; i < 5; ++i) {
      if (!detail::parseDouble(f[i], &v[i]) || !std::isfinite(v[i])) {
        *err = detail::lineError(name, number,
                                 std::string(kFieldName[i]) + " " + detail::quoted(f[i]) + " is not a finite number");
        return Status::kBadData;
      }
    }
    if (points.size() >= std::size_t(kMaxReferencePoints)) {
      *err = detail::lineError(name, number, "more than " + std::to_string(kMaxReferencePoints) + " points");
      return Status::kBadData;
    }
    ReferencePoint<double> p;
    p.X_W = Vec3<double>(v[0], v[1], v[2]);
    p.uv = Vec2<double>(v[3], v[4]);
    points.push_back(p);
  }
  if (points.size() < 4) {
    *err = detail::fileError(name, std::to_string(points.size()) +
                                       " reference points, at least 4 are needed (one 'X Y Z u v' a line)");
    return Status::kBadData;
  }
  *out = std::move(points);
  return Status::kOk;
}

Status readReferencePoints(const std::string& path, std::vector<ReferencePoint<double>>* out, std::string* error) {
  return detail::readThenParse(path, out, error, parseReferencePoints);
}

}  // namespace didslam::file
