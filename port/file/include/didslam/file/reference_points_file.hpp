// Reference-point files for the metric start (SPEC §9, Algorithm 2).
//
// Format: one point a line, `X Y Z u v` — world coordinates in metres, then
// the (distorted, as seen) pixel of the point in the first frame; blanks
// between the numbers; '#' starts a comment that runs to the end of the line;
// blank and comment lines are ignored. Every number must be finite. At least
// 4 points (PnP needs them) and at most kMaxReferencePoints.
#pragma once

#include <didslam/pose.hpp>
#include <didslam/status.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace didslam::file {

/// More points than this is refused: the metric start uses a handful, and a
/// bound keeps a runaway file from growing memory.
constexpr int kMaxReferencePoints = 4096;

/// Reads `path`. kNotFound: no such file; kBadData: unreadable, a line that
/// is not 5 finite numbers (error "path:line: reason"), fewer than 4 or more
/// than kMaxReferencePoints points ("path: reason"). On error *out is
/// unchanged; on success it holds the points in file order.
Status readReferencePoints(const std::string& path, std::vector<ReferencePoint<double>>* out,
                           std::string* error);

/// The same for text in memory; `name` starts the error messages.
/// kInvalidArgument for a null `out`.
Status parseReferencePoints(std::string_view text, const std::string& name,
                            std::vector<ReferencePoint<double>>* out, std::string* error);

}  // namespace didslam::file
