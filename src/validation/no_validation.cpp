// No validation, the other baseline: every pair is accepted. The reported D²
// and gate are those of the full set, so a replay shows what HOHCT would
// have faced at level 0.
#include <didslam/validation.hpp>

namespace didslam::validation {

template <typename S>
Status validateNone(const Problem<S>& problem, const S* thresholds, const Workspace<S>& ws,
                    std::uint8_t* accepted, ValidationResult<S>* result) {
  const Status checked = checkProblem(problem, ws.capacity);
  if (!ok(checked)) return checked;
  const int m = problem.m;
  *result = ValidationResult<S>{};
  result->method = ValidationMethod::kNone;
  result->m = m;
  for (int j = 0; j < m; ++j) accepted[j] = 1;
  S d2 = S(0);
  const Status joint = subsetD2(problem, accepted, ws, &d2);
  if (!ok(joint)) return joint;
  result->d2 = d2;
  result->threshold = thresholds[2 * m];
  return Status::kOk;
}

template Status validateNone<float>(const Problem<float>&, const float*, const Workspace<float>&,
                                    std::uint8_t*, ValidationResult<float>*);
template Status validateNone<double>(const Problem<double>&, const double*,
                                     const Workspace<double>&, std::uint8_t*,
                                     ValidationResult<double>*);

}  // namespace didslam::validation
