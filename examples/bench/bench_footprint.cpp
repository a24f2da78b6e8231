// didslam_bench_footprint: the footprint table of the README — sizeof the
// filter and the deepest stack any filter call reaches — for the float and
// double configurations of this build, and where the bytes of an Engine are
// (its parts by type, and what is left for its own per-frame scratch).
//
// Stack depth is measured, not estimated: before each call the stack below
// the caller is painted with a pattern, and afterwards the lowest overwritten
// byte gives the depth the call (with everything it called) reached. The run
// is the measurement-level simulation with features removed and re-added, so
// every filter entry point is exercised at full state size.
#include <didslam/engine.hpp>
#include <didslam/filter.hpp>
#include <didslam/sim/measurement_sim.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace didslam;

namespace {

constexpr std::size_t kProbeBytes = 64 * 1024;  // painted below the caller
constexpr std::size_t kMargin = 512;             // left for the painter itself
constexpr unsigned char kPaint = 0xA5;

std::size_t g_deepest = 0;

/// Runs op and records how deep below this frame the stack went.
template <typename Op>
__attribute__((noinline)) void probe(Op&& op) {
  volatile unsigned char* top = static_cast<volatile unsigned char*>(__builtin_frame_address(0));
  volatile unsigned char* low = top - kProbeBytes;
  for (volatile unsigned char* p = low; p < top - kMargin; ++p) *p = kPaint;
  op();
  volatile unsigned char* p = low;
  while (p < top - kMargin && *p == kPaint) ++p;
  const std::size_t depth = std::size_t(top - p);
  if (depth > g_deepest) g_deepest = depth;
}

template <typename Cfg>
std::size_t deepestStack() {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  static F filter;
  static sim::MeasurementSim<64> sim;
  static Measurement<S> meas[F::kMaxMeasurements];
  g_deepest = 0;
  sim::MeasurementSimParams params;
  params.points = F::kMaxFeatures < 64 ? F::kMaxFeatures : 64;
  if (!sim.init(params, 3)) std::abort();
  CameraState<S> xv;
  CameraCovariance<S> P0;
  sim.initialEstimate<S>(xv, P0);
  probe([&] { static_cast<void>(filter.reset(xv, P0)); });
  for (int j = 0; j < params.points; ++j) {
    Vec6<S> y;
    Mat6<S> Py;
    if (!sim.pointPrior<S>(j, y, Py)) std::abort();
    probe([&] { static_cast<void>(filter.addFeature(y, Mat<S, 6, 13>::Zero(), Py, nullptr)); });
  }
  const CameraModel<S> camera = sim.camera<S>();
  for (int k = 0; k < 100; ++k) {
    sim.step();
    probe([&] { static_cast<void>(filter.predict(S(sim.dt()), sim.motionNoise<S>())); });
    int m = 0;
    for (int i = 0; i < filter.featureCount(); ++i) {
      Status st = Status::kOk;
      probe([&] { st = filter.predictMeasurement(i, camera, meas[m]); });
      Vec2<double> z;
      if (st != Status::kOk || !sim.observe(i, 5.0, z)) continue;
      meas[m++].z = z.cast<S>();
    }
    if (m > 0) {
      probe([&] { static_cast<void>(filter.computeInnovation(meas, m)); });
      probe([&] { static_cast<void>(filter.update(nullptr)); });
    }
    if (k % 20 == 19) {
      const Vec6<S> y = filter.feature(0);
      probe([&] { static_cast<void>(filter.removeFeature(0)); });
      probe([&] {
        static_cast<void>(filter.addFeature(y, Mat<S, 6, 13>::Zero(), Mat6<S>::Identity() * S(1e-4), nullptr));
      });
    }
  }
  return g_deepest;
}

// The Engine's parts by their types (its members are private; what the parts
// do not cover is the engine's own scratch and bookkeeping).
template <typename Cfg>
void printEngineParts(const char* name) {
  using S = typename Cfg::Scalar;
  struct Part {
    const char* what;
    std::size_t bytes;
  };
  const Part parts[] = {
      {"Filter (x, packed lower P, P H^T, S factored in place, the innovation's Jacobians)",
       sizeof(Filter<Cfg>)},
      {"BatchValidator (workspace of every method, N_max pairs; its matrix in P H^T)",
       sizeof(typename Engine<Cfg>::Validator)},
      {"CandidateStore (candidates, corners, detection grid)", sizeof(CandidateStore<Cfg>)},
      {"FeatureMap (per-feature records and patches)", sizeof(FeatureMap<Cfg>)},
      {"RelocalisationMap (world points and patches kept for a lost engine)",
       sizeof(RelocalisationMap<Cfg>)},
      {"CameraModel", sizeof(CameraModel<S>)},
      {"EngineParams", sizeof(EngineParams<S>)},
  };
  std::size_t sum = 0;
  std::printf("\n| sizeof(Engine<%s>) = %zu B | bytes |\n|---|---|\n", name, sizeof(Engine<Cfg>));
  for (const Part& p : parts) {
    std::printf("| %s | %zu |\n", p.what, p.bytes);
    sum += p.bytes;
  }
  std::printf("| the rest (measurements, flags, counters) | %zu |\n",
              sizeof(Engine<Cfg>) - sum);

  // The big members inside those parts, from their types and capacities (not
  // summed: each is part of a row above).
  using F = Filter<Cfg>;
  using Store = CandidateStore<Cfg>;
  const std::size_t dim = std::size_t(F::kMaxDim), rows = std::size_t(F::kMaxRows);
  const std::size_t validator_rows = std::size_t(Engine<Cfg>::Validator::kRows);
  const Part inside[] = {
      {"Filter: P, lower triangle packed (dim (dim + 1) / 2)", sizeof(S) * dim * (dim + 1) / 2},
      {"Filter: P H^T (dim x 2 N_max), also the corner detector's workspace and the "
       "validator's matrix",
       F::kScratchBytes},
      {"Filter: S (2 N_max square), factored in place", sizeof(S) * rows * rows},
      {"Filter: the pending innovation's Jacobians (N_max)",
       sizeof(FeatureJacobian<S>) * std::size_t(Cfg::kMaxMeasurements)},
      {"BatchValidator: its matrix (2 N_max square), lent from P H^T",
       sizeof(S) * validator_rows * validator_rows},
      {"CandidateStore: candidates (patch, pixels, pose, packed pose covariance)",
       sizeof(typename Store::Candidate) * std::size_t(Store::kCapacity)},
      {"CornerDetector workspace (in P H^T when it fits)", CornerDetector::kWorkspaceBytes},
      {"Engine: measurements (N_max)", sizeof(Measurement<S>) * std::size_t(Cfg::kMaxFeatures)},
  };
  std::printf("\n| inside those parts | bytes |\n|---|---|\n");
  for (const Part& p : inside) std::printf("| %s | %zu |\n", p.what, p.bytes);
  std::printf("| corner detector in the filter's scratch | %s |\n",
              Store::kDetectsInFilterScratch ? "yes" : "no (its own workspace)");
}

}  // namespace

int main() {
  std::printf("didslam footprint, N_max = %d features (state dim %d), measurement rows <= %d\n",
              ConfigF::kMaxFeatures, ConfigF::kMaxStateDim, 2 * ConfigF::kMaxMeasurements);
  std::printf("| configuration | sizeof(Filter) | deepest stack of a filter call |\n");
  std::printf("|---|---|---|\n");
  const std::size_t sf = deepestStack<ConfigF>();
  std::printf("| float,  N_max %d | %zu B | %zu B |\n", ConfigF::kMaxFeatures,
              sizeof(Filter<ConfigF>), sf);
  const std::size_t sd = deepestStack<ConfigD>();
  std::printf("| double, N_max %d | %zu B | %zu B |\n", ConfigD::kMaxFeatures,
              sizeof(Filter<ConfigD>), sd);
  printEngineParts<ConfigF>("float");
  return 0;
}
