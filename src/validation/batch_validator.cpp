// BatchValidator: the validators with their scratch and chi-square gates,
// sized by a Config. The methods themselves live in hohct.cpp, jcbb.cpp,
// onepoint_ransac.cpp, individual_compatibility.cpp and no_validation.cpp,
// over views.
#include <didslam/chi_square.hpp>
#include <didslam/sinks.hpp>
#include <didslam/validation.hpp>

#include <cmath>

namespace didslam {

const char* toString(ValidationMethod method) {
  switch (method) {
    case ValidationMethod::kNone: return "none";
    case ValidationMethod::kIndividual: return "ic";
    case ValidationMethod::kHohct: return "hohct";
    case ValidationMethod::kJcbb: return "jcbb";
    case ValidationMethod::kOnePointRansac: return "onepoint";
  }
  return "unknown";
}

namespace validation {

template <typename S>
Status fillThresholds(double confidence, int maxDof, S* thresholds) {
  if (!(confidence > 0.0) || !(confidence < 1.0) || maxDof < 0) return Status::kInvalidArgument;
  thresholds[0] = S(0);  // the empty hypothesis: D² = 0 passes
  for (int d = 1; d <= maxDof; ++d) {
    double q = 0.0;
    const Status s = chiSquareQuantile(d, confidence, &q);
    if (!ok(s)) return s;
    thresholds[d] = static_cast<S>(q);
  }
  return Status::kOk;
}

template Status fillThresholds<float>(double, int, float*);
template Status fillThresholds<double>(double, int, double*);

}  // namespace validation

template <typename ConfigT, int MaxPairs, bool OwnsMatrix>
BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::BatchValidator() {
  const Status s = configure(ValidationOptions{});
  DIDSLAM_ASSERT(ok(s));  // the defaults are valid
}

template <typename ConfigT, int MaxPairs, bool OwnsMatrix>
Status BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::configure(const ValidationOptions& options) {
  if (!(options.confidence > 0.0) || !(options.confidence < 1.0) || options.max_rejected < 0 ||
      options.max_rejected > kMaxRejectDepth || options.hypothesis_budget < 1 ||
      options.node_budget < 1 || !(options.one_point_threshold_px > 0.0f) ||
      !std::isfinite(options.one_point_threshold_px) || !(options.one_point_success > 0.0f) ||
      !(options.one_point_success <= 1.0f) || options.one_point_max_hypotheses < 1)
    return Status::kInvalidArgument;
  // Recompute the gates only when tau changes: ~2 M_max quantiles.
  if (options.confidence != options_.confidence || thresholds_[1] == Scalar(0)) {
    Scalar fresh[kRows + 1];
    const Status s = validation::fillThresholds(options.confidence, kRows, fresh);
    if (!ok(s)) return s;
    for (int d = 0; d <= kRows; ++d) thresholds_[d] = fresh[d];
  }
  options_ = options;
  return Status::kOk;
}

template <typename ConfigT, int MaxPairs, bool OwnsMatrix>
validation::Workspace<typename BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::Scalar>
BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::workspace(Scalar* matrix) {
  validation::Workspace<Scalar> ws;
  ws.capacity = kMaxPairs;
  ws.matrix = matrix;
  ws.vec_a = vec_a_;
  ws.vec_b = vec_b_;
  ws.vec_c = vec_c_;
  ws.vec_d = vec_d_;
  ws.pair_blocks = pair_blocks_;
  ws.depth_factor = depth_factor_;
  ws.depth_vec = depth_vec_;
  ws.depth_d2 = depth_d2_;
  ws.node_d2 = node_d2_;
  ws.index = index_;
  ws.node_count = node_count_;
  ws.best_index = best_index_;
  ws.stage = stage_;
  return ws;
}

template <typename ConfigT, int MaxPairs, bool OwnsMatrix>
Status BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::validate(ValidationMethod method,
                                                           ConstMatrixView<Scalar> S_joint,
                                                           const Scalar* g, std::uint8_t* accepted,
                                                           ValidationResult<Scalar>* result) {
  if (!OwnsMatrix) return Status::kInvalidArgument;
  return validate(method, S_joint, g, accepted, result, matrix_);
}

template <typename ConfigT, int MaxPairs, bool OwnsMatrix>
Status BatchValidator<ConfigT, MaxPairs, OwnsMatrix>::validate(ValidationMethod method,
                                                           ConstMatrixView<Scalar> S_joint,
                                                           const Scalar* g, std::uint8_t* accepted,
                                                           ValidationResult<Scalar>* result,
                                                           Scalar* matrix) {
  if (accepted == nullptr || result == nullptr || matrix == nullptr)
    return Status::kInvalidArgument;
  validation::Problem<Scalar> problem;
  problem.m = S_joint.rows / 2;
  problem.g = g;
  problem.S_joint = S_joint;
  if (S_joint.rows % 2 != 0) return Status::kInvalidArgument;
  const validation::Workspace<Scalar> ws = workspace(matrix);
  switch (method) {
    case ValidationMethod::kNone:
      return validation::validateNone(problem, thresholds_, ws, accepted, result);
    case ValidationMethod::kIndividual:
      return validation::validateIndividual(problem, thresholds_, ws, accepted, result);
    case ValidationMethod::kHohct:
      return validation::validateHohct(problem, options_, thresholds_, ws, accepted, result);
    case ValidationMethod::kJcbb:
      return validation::validateJcbb(problem, options_, thresholds_, ws, accepted, result);
    case ValidationMethod::kOnePointRansac:
      return validation::validateOnePointRansac(problem, options_, thresholds_, ws, accepted,
                                                result);
  }
  return Status::kInvalidArgument;
}

template class BatchValidator<ConfigF>;
template class BatchValidator<ConfigD>;
#if DIDSLAM_MAX_PAIRS != DIDSLAM_MAX_FEATURES
template class BatchValidator<ConfigF, ConfigF::kMaxMeasurements>;
template class BatchValidator<ConfigD, ConfigD::kMaxMeasurements>;
#endif
template class BatchValidator<ConfigF, ConfigF::kMaxMeasurements, false>;
template class BatchValidator<ConfigD, ConfigD::kMaxMeasurements, false>;

}  // namespace didslam
