// Camera calibration files (SPEC §3): the format of
// shared/data/vamr_checkerboard/calibration.txt.
//
// Format: one line of 11 numbers, `width height fx fy cx cy k1 k2 p1 p2 k3`
// (pixels; pinhole + radial-tangential distortion, OpenCV convention), and
// optionally a twelfth, `readout_s` (a rolling shutter's seconds from the
// first row to the last, 0..1; left out: a global shutter), blanks
// between them; '#' starts a comment that runs to the end of the line; blank
// and comment lines are ignored. Exactly one such line: a second one is an
// error (a file meant for two cameras must not silently give the first).
// width, height: integers 1..32767; fx, fy: finite and > 0; cx, cy, k1..k3:
// finite.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/status.hpp>

#include <string>
#include <string_view>

namespace didslam::file {

/// Reads `path`. kNotFound: no such file; kBadData: unreadable, or the text is
/// not one valid calibration line. *error is one line, "path: reason" or
/// "path:line: reason". On error *out is unchanged.
Status readCalibrationFile(const std::string& path, CameraIntrinsics<double>* out, std::string* error);

/// The same for text in memory; `name` starts the error messages.
/// kInvalidArgument for a null `out`.
Status parseCalibration(std::string_view text, const std::string& name, CameraIntrinsics<double>* out,
                        std::string* error);

}  // namespace didslam::file
