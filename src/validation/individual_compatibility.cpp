// Individual compatibility, the baseline of SPEC §5: each pair alone against
// chi2(2, tau), D²_j = g_j^T S_jj^-1 g_j. It ignores the correlation between
// pairs through the camera pose, which is exactly what the batch tests use.
#include <didslam/validation.hpp>

#include "validation/validation_detail.hpp"

namespace didslam::validation {

template <typename S>
Status validateIndividual(const Problem<S>& problem, const S* thresholds, const Workspace<S>& ws,
                          std::uint8_t* accepted, ValidationResult<S>* result) {
  const Status checked = checkProblem(problem, ws.capacity);
  if (!ok(checked)) return checked;
  const int m = problem.m;
  const ConstMatrixView<S> Sj = problem.S_joint;
  *result = ValidationResult<S>{};
  result->method = ValidationMethod::kIndividual;
  result->m = m;
  int kept = 0;
  for (int j = 0; j < m; ++j) {
    S d2j = S(0);
    if (!detail::quadForm2(Sj(2 * j, 2 * j), Sj(2 * j + 1, 2 * j), Sj(2 * j + 1, 2 * j + 1),
                           problem.g[2 * j], problem.g[2 * j + 1], &d2j))
      return Status::kNotPositiveDefinite;
    accepted[j] = d2j <= thresholds[2] ? 1 : 0;
    kept += accepted[j];
  }
  // The reported D² is that of the accepted set jointly, so it can be held
  // against the batch tests; it may well exceed chi2(2|A|, tau).
  S d2 = S(0);
  const Status joint = subsetD2(problem, accepted, ws, &d2);
  if (!ok(joint)) return joint;
  result->r = m - kept;
  result->d2 = d2;
  result->threshold = thresholds[2];
  result->evaluated = m;
  return Status::kOk;
}

template Status validateIndividual<float>(const Problem<float>&, const float*,
                                          const Workspace<float>&, std::uint8_t*,
                                          ValidationResult<float>*);
template Status validateIndividual<double>(const Problem<double>&, const double*,
                                           const Workspace<double>&, std::uint8_t*,
                                           ValidationResult<double>*);

}  // namespace didslam::validation
