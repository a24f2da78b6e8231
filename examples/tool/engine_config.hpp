// The `--config FILE` format of `didslam run`: the engine's runtime
// parameters (EngineParams, SPEC §2, §4, §5, §7–§9) as `key = value` lines.
//
//     # comments from '#' to the end of the line; blank lines allowed
//     sigma_px = 1.0
//     validator = hohct          # hohct | jcbb | ic | none
//     b_min = 0.03
//
// Keys are the EngineParams field paths (search.*, track.*, detector.* and
// validation.* for the nested ones, e.g. `search.tau_ncc`); `didslam run
// --help-config` lists them with their defaults. A key an earlier version
// took (`tau_ncc`, `tau_track`, ...) is an error naming its new key
// ("<name>:<line>: 'tau_ncc' was renamed 'search.tau_ncc'").
// Every key may appear at most once. An unknown key, a repeated key, a value
// that is not a number, not finite, or out of its range is an error naming
// the line; the values are then not applied. Range checks here are the
// obvious ones (positive sigmas, probabilities in (0, 1)); Engine::init
// checks the rest.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

#include <didslam/engine.hpp>

namespace didslam::tool {

/// Parses `text` (the file's contents; `name` is used in messages) into
/// *params, which keeps its values for keys the text does not set. False on
/// the first bad line, with *error = "<name>:<line>: <reason>" and *params
/// unchanged.
bool parseEngineConfig(std::string_view text, const std::string& name,
                       EngineParams<float>* params, std::string* error);

/// Reads the file at `path` and parses it as above; the error names the file.
bool readEngineConfig(const std::string& path, EngineParams<float>* params, std::string* error);

/// A key an earlier version took and the key that replaced it.
struct RenamedKey {
  const char* old_key;
  const char* new_key;
};

/// The renamed keys (*count of them, static storage): parsing an old key is
/// the error "<name>:<line>: '<old_key>' was renamed '<new_key>'".
const RenamedKey* renamedEngineConfigKeys(int* count);

/// Writes every key with the value it has in `params`, one `key = value`
/// line each, in a form parseEngineConfig reads back to the same values.
void writeEngineConfig(std::FILE* out, const EngineParams<float>& params);

}  // namespace didslam::tool
