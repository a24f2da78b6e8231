// Fuzzes the reference-point parser (reference_points_file.hpp).
#include <didslam/file/reference_points_file.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace didslam;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<ReferencePoint<double>> points;
  std::string error;
  const Status s = file::parseReferencePoints(text, "refs.txt", &points, &error);
  if (s == Status::kOk) {
    if (points.size() < 4 || points.size() > std::size_t(file::kMaxReferencePoints)) std::abort();
    for (const auto& p : points)
      if (!p.X_W.allFinite() || !p.uv.allFinite()) std::abort();
  } else if (!points.empty() || error.empty() || error.find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
