// didslam_bench_filter: cost of one filter step — predict, and the batch
// update with 2n measurement rows — at n = 8, 16, 32 features, float and
// double, set beside the flop counts of a dense EKF and of this filter's own
// arithmetic floor.
//
//   didslam_bench_filter                 times (median of repeated calls)
//   valgrind --tool=callgrind --callgrind-out-file=cg.out \
//     didslam_bench_filter --callgrind cg.out
//                                        instructions per call, repeatable
//
// Under callgrind the program zeroes the counters before each measured block,
// dumps them after it (CALLGRIND_DUMP_STATS_AT) and reads the dump back, so
// the printed instruction counts cover exactly the measured calls.
#include <didslam/filter.hpp>
#include <didslam/sim/measurement_sim.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "callgrind_counter.hpp"

using namespace didslam;

namespace {

using Sim = sim::MeasurementSim<64>;

const char* g_callgrind_out = nullptr;  // --callgrind FILE
bench::CallgrindCounter* g_counter = nullptr;

/// Instructions of `reps` calls of op, per call; -1 when not under callgrind.
template <typename Op>
double instructionsPerCall(Op&& op, int reps) {
  const long long total = g_counter->count([&] {
    for (int i = 0; i < reps; ++i) op();
  });
  return total < 0 ? -1 : double(total) / reps;
}

/// Median wall time of one call, microseconds.
template <typename Op>
double medianMicros(Op&& op, int reps) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto a = std::chrono::steady_clock::now();
    op();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(b - a).count());
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[size_t(reps / 2)];
}

struct Flops {
  double dense_predict, floor_predict, dense_update, floor_update;
};

/// Flops (a multiply-add is 2) for n features and p = 2n rows.
Flops flopCounts(int n) {
  const double d = StateLayout::dim(n), p = 2.0 * n, c = StateLayout::kCameraDim;
  Flops f;
  // Dense EKF: F P F^T as two dense products (4 d³); this filter: F_v P_vv
  // F_v^T plus F_v P_vy (2·13²·6n) — the Eq. 6 sparsity.
  f.dense_predict = 4 * d * d * d;
  f.floor_predict = 4 * c * c * c + 2 * c * c * (d - c);
  // Dense EKF: H P (2 p d²), (H P) H^T (2 p² d), Cholesky (p³/3), the gain
  // solve (2 p² d), P -= W (H P) (2 p d²).
  f.dense_update = 4 * p * d * d + 4 * p * p * d + p * p * p / 3;
  // This filter: P H^T over the 13 non-zero columns of each row (2·13 p d),
  // S from it (13 p²), Cholesky (p³/3), X = P H^T L^-T (p² d), x += X w
  // (2 p d), and the symmetric rank-p downdate on one triangle (p d²).
  f.floor_update = 2 * 13 * p * d + 13 * p * p + p * p * p / 3 + p * p * d + 2 * p * d + p * d * d;
  return f;
}

template <typename Cfg>
void benchOne(int n) {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  static F filter;
  static Sim sim;
  static Measurement<S> meas[F::kMaxMeasurements];
  sim::MeasurementSimParams params;
  params.points = n;
  if (!sim.init(params, 42)) std::abort();
  CameraState<S> xv;
  CameraCovariance<S> P0;
  sim.initialEstimate<S>(xv, P0);
  // At rest, so hundreds of repeated predictions keep every point in view.
  xv.template segment<6>(StateLayout::kV).setZero();
  if (filter.reset(xv, P0) != Status::kOk) std::abort();
  for (int j = 0; j < n; ++j) {
    Vec6<S> y;
    Mat6<S> Py;
    if (!sim.pointPrior<S>(j, y, Py) || filter.addFeature(y, Mat<S, 6, 13>::Zero(), Py, nullptr) != Status::kOk)
      std::abort();
  }
  const CameraModel<S> camera = sim.camera<S>();
  const MotionNoise<S> noise = sim.motionNoise<S>();
  const S dt = S(sim.dt());
  // All n features measured (2n rows): z = h + 0.5 px, so the update is
  // small and the state stays put over many repetitions.
  auto measureAll = [&] {
    for (int i = 0; i < n; ++i) {
      if (filter.predictMeasurement(i, camera, meas[i]) != Status::kOk) std::abort();
      meas[i].z = meas[i].h + Vec2<S>(S(0.5), S(-0.5));
    }
  };
  auto predict = [&] {
    if (filter.predict(dt, noise) != Status::kOk) std::abort();
  };
  auto update = [&] {
    if (filter.computeInnovation(meas, n) != Status::kOk) std::abort();
    if (filter.update(nullptr) != Status::kOk) std::abort();
  };
  measureAll();
  const int reps = g_callgrind_out ? 20 : 400;
  const double ir_predict = instructionsPerCall(predict, reps);
  const double t_predict = g_callgrind_out ? -1 : medianMicros(predict, reps);
  // update consumes its innovation: each timed call re-measures first (the
  // measurement prediction is timed separately and subtracted).
  const double ir_measure = instructionsPerCall(measureAll, reps);
  const double t_measure = g_callgrind_out ? -1 : medianMicros(measureAll, reps);
  auto measureAndUpdate = [&] {
    measureAll();
    update();
  };
  const double ir_mu = instructionsPerCall(measureAndUpdate, reps);
  const double t_mu = g_callgrind_out ? -1 : medianMicros(measureAndUpdate, reps);
  const Flops f = flopCounts(n);
  const char* type = sizeof(S) == 4 ? "float" : "double";
  if (g_callgrind_out) {
    const double ir_update = ir_mu - ir_measure;
    std::printf("%-6s %3d %4d %4d | %10.0f %10.0f %11.0f %6.2f | %10.0f %10.0f %11.0f %6.2f\n", type,
                n, filter.dim(), 2 * n, ir_predict, f.floor_predict, f.dense_predict,
                ir_predict / f.floor_predict, ir_update, f.floor_update, f.dense_update,
                ir_update / f.floor_update);
  } else {
    std::printf("%-6s %3d %4d %4d | %9.2f %11.0f %11.0f | %9.2f %9.2f %11.0f %11.0f\n", type, n,
                filter.dim(), 2 * n, t_predict, f.floor_predict, f.dense_predict, t_mu - t_measure,
                t_measure, f.floor_update, f.dense_update);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--callgrind") == 0 && i + 1 < argc) {
      g_callgrind_out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: didslam_bench_filter [--callgrind FILE]\n"
                           "  under valgrind --tool=callgrind --callgrind-out-file=FILE\n");
      return 2;
    }
  }
  static bench::CallgrindCounter counter(g_callgrind_out);
  g_counter = &counter;
  if (g_callgrind_out && !counter.active()) {
    std::fprintf(stderr, "--callgrind: run me under valgrind --tool=callgrind "
                         "--callgrind-out-file=%s\n", g_callgrind_out);
    return 2;
  }
  std::printf("didslam filter step, N_max = %d; sizeof Filter<float> = %zu B, Filter<double> = %zu B\n",
              ConfigF::kMaxFeatures, sizeof(Filter<ConfigF>), sizeof(Filter<ConfigD>));
  if (g_callgrind_out) {
    std::printf("instructions per call (callgrind); floor = this filter's own flop count, "
                "dense = a dense EKF's\n");
    std::printf("scalar   n  dim rows | predict Ir      floor       dense Ir/flop | update Ir      floor       dense Ir/flop\n");
  } else {
    std::printf("median microseconds per call on this machine (noisy: compare within one run)\n");
    std::printf("scalar   n  dim rows | predict us  floor flop  dense flop | update us measure us  floor flop  dense flop\n");
  }
  for (int n : {8, 16, 32}) {
    if (n > ConfigF::kMaxFeatures) continue;
    benchOne<ConfigF>(n);
    benchOne<ConfigD>(n);
  }
  return 0;
}
