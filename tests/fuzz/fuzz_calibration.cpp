// Fuzzes the calibration parser (calibration_file.hpp).
#include <didslam/file/calibration_file.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace didslam;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CameraIntrinsics<double> k;
  std::string error;
  const Status s = file::parseCalibration(text, "calibration.txt", &k, &error);
  if (s == Status::kOk) {
    if (k.width < 1 || k.height < 1 || !(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.k3))
      std::abort();
  } else if (error.empty() || error.find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
