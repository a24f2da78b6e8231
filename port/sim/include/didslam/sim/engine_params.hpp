// The engine parameters the synthetic camera calls for in the default
// configuration (N_max 32, 424x240): where its room and its renderer differ
// from the paper's real camera (SPEC §4, §7). One definition for `didslam
// run`, the engine tests and the benchmark, so they all run the same engine.
// (The firmware's smaller configuration keeps sigma_px 1 and no cap:
// examples/firmware/main.cpp says why.)
#pragma once

#include <didslam/engine.hpp>

namespace didslam::sim {

/// EngineParams defaults, except:
/// - b_min = 0.05 m: the room is a few metres across and the rail 1 m long;
///   a 5 cm baseline gives the paper's 5° parallax at ~0.6 m (the paper's
///   0.15 m is for a larger scene).
/// - sigma_px = 0.2 px: R_uv is the match noise, and the renderer's matches
///   are far more precise than the paper's camera (1 px). On the clean rail
///   the innovations are 0.067 px RMS, which bounds the match noise from
///   above (they include the prediction error); 0.2 px keeps a threefold
///   margin. With 1 px, R was ~15 times too wide and wrong pairs a few pixels
///   off hid in every joint test (README, "Engine").
/// - max_promotions_per_frame = 2: candidates detected in one frame reach
///   the parallax in one frame, and a burst of promotions distorted the map
///   (README, "Engine", for what each change measured).
template <typename S>
EngineParams<S> syntheticEngineParams() {
  EngineParams<S> p;
  p.b_min = S(0.05);
  p.sigma_px = S(0.2);
  p.max_promotions_per_frame = 2;
  return p;
}

}  // namespace didslam::sim
