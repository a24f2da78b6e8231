// Fuzzes the tool's `--config` parser (examples/tool/engine_config.hpp).
// A failed parse must leave the parameters as they were.
#include "engine_config.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

using namespace didslam;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  EngineParams<float> params;
  const EngineParams<float> before = params;
  std::string error;
  const bool ok = tool::parseEngineConfig(text, "config.txt", &params, &error);
  if (!ok) {
    if (error.empty() || error.find('\n') != std::string::npos) std::abort();
    // Unchanged on error (the header's promise), compared field by field
    // through the bytes: EngineParams is a plain aggregate of numbers.
    if (std::memcmp(&params, &before, sizeof params) != 0) std::abort();
  }
  return 0;
}
