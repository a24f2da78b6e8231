// The engine parameters the synthetic camera calls for: where its room and
// its renderer differ from the paper's real camera (SPEC §4, §7). One
// definition for every user of the synthetic sequence — `didslam run`, the
// engine tests, the benchmark and the firmware — so they all run the same
// engine.
#pragma once

#include <didslam/engine.hpp>

namespace didslam::sim {

/// EngineParams defaults, except:
/// - b_min = 0.05 m: the room is a few metres across and the rail 1 m long;
///   a 5 cm baseline gives the paper's 5° parallax at ~0.6 m (the paper's
///   0.15 m is for a larger scene).
/// - sigma_px = 0.5 px: R_uv is the match noise, and the renderer's matches
///   are far more precise than the paper's camera (1 px): on the clean rail
///   the innovations are 0.067 px RMS, an upper bound on the match noise
///   (they include the prediction error). With 1 px, wrong pairs a few
///   pixels off hid in every joint test. Tighter is not better: at 0.3 and
///   0.2 px the 20 000-frame benchmark run diverged at a rail turnaround
///   (frame ~1650) and lost its map, at 0.5 px it did not (docs/engine.md).
/// - max_promotions_per_frame = 2: candidates detected in one frame reach
///   the parallax in one frame, and a burst of promotions distorted the map.
/// - sigma_alpha = 2 rad/s²: the synthetic trajectories turn as smoothly as
///   the paper's (sigma² = 4); the library default is set for real footage.
/// - track.tau_ncc = 0.9: the renderer's patches match their true track almost
///   exactly, so a stricter candidate threshold costs nothing and keeps the
///   moving panel's look-alikes out of the map (panel from 4 s, seeds 1-3,
///   HOHCT / none: 22.6 / 46.7, 22.4 / 79.8, 27.0 / 67.6 mm; with the
///   library's 0.85: 285.6 / 369.7, 44.6 / 78.3, 52.1 / 76.7 mm). Real
///   footage needs 0.85 (docs/engine.md).
template <typename S>
EngineParams<S> syntheticEngineParams() {
  EngineParams<S> p;
  p.b_min = S(0.05);
  p.sigma_px = S(0.5);
  p.max_promotions_per_frame = 2;
  p.sigma_alpha = S(2);
  p.track.tau_ncc = 0.9f;
  return p;
}

}  // namespace didslam::sim
