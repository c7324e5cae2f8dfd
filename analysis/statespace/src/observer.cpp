#include "analysis/statespace/observer.hpp"

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/poles.hpp"
#include "analysis/statespace/state_space.hpp"

namespace delaylmi::analysis::statespace {

ObserverResult place_observer(const Eigen::MatrixXd& A,
                              const Eigen::MatrixXd& C,
                              const std::vector<std::complex<double>>& poles) {
  detail::require_square(A, "place_observer", "A");
  detail::require_shape(C, C.rows(), A.rows(), "place_observer", "C");
  const PlacementResult p = place(A.transpose(), C.transpose(), poles);
  ObserverResult r;
  r.L = p.K.transpose();
  r.error_pole_detail = eigenvalues_with_condition(A - r.L * C);
  r.error_poles = values(r.error_pole_detail);
  r.max_pole_error = p.max_pole_error;
  return r;
}

ObserverResult lq_observer(const Eigen::MatrixXd& A,
                           const Eigen::MatrixXd& C,
                           const Eigen::MatrixXd& Qo,
                           const Eigen::MatrixXd& Ro) {
  detail::require_square(A, "lq_observer", "A");
  detail::require_shape(C, C.rows(), A.rows(), "lq_observer", "C");
  const LqrResult q = lqr(A.transpose(), C.transpose(), Qo, Ro);
  ObserverResult r;
  r.L = q.K.transpose();
  r.error_pole_detail = eigenvalues_with_condition(A - r.L * C);
  r.error_poles = values(r.error_pole_detail);
  r.riccati_residual_rel = q.riccati_residual_rel;
  return r;
}

Eigen::MatrixXd observer_closed_loop(const Eigen::MatrixXd& A,
                                     const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& C,
                                     const Eigen::MatrixXd& K,
                                     const Eigen::MatrixXd& L) {
  const StateSpace sys = make_state_space(A, B, C);
  const Eigen::Index n = sys.states(), m = sys.inputs(), p = sys.outputs();
  detail::require_shape(K, m, n, "observer_closed_loop", "K");
  detail::require_shape(L, n, p, "observer_closed_loop", "L");
  detail::require_finite(K, "observer_closed_loop", "K");
  detail::require_finite(L, "observer_closed_loop", "L");
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = A - B * K;
  M.topRightCorner(n, n) = B * K;
  M.bottomRightCorner(n, n) = A - L * C;
  return M;
}

}  // namespace delaylmi::analysis::statespace
