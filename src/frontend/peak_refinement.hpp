// Sub-pixel refinement of a ZNCC peak, shared by active search and candidate
// tracking (SPEC §4 allows it "beyond the paper"). Private.
#pragma once

#include <didslam/image.hpp>
#include <didslam/patch.hpp>

namespace didslam::frontend::detail {

/// The sub-pixel offset (dx, dy), each in [-0.5, 0.5], of the maximum of the
/// 3x3 score neighbourhood s[1 + j][1 + i] (i, j in {-1, 0, 1}; s[1][1] is
/// the integer peak). Entries equal to kZnccNoScore are missing (window off
/// the image or flat). With all nine present and a concave fit: the maximum
/// of the 2-D quadratic through the centre row and column with its cross
/// term from the diagonals; otherwise a 1-D parabola along each axis that
/// has both neighbours and curves down; otherwise 0.
void refinePeak(const float s[3][3], float& dx, float& dy);

/// Scores the eight neighbours of the integer peak (x, y) (whose score is
/// `peakScore`; neighbours whose window does not fit count as missing) and
/// refines. Costs at most eight ZNCC evaluations.
void refinePeakAt(const Patch& patch, const GreyImageView& image, int x, int y, float peakScore,
                  float& dx, float& dy);

}  // namespace didslam::frontend::detail
