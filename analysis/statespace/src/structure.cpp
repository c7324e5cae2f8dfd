#include "analysis/statespace/structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>
#include <fmt/core.h>

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/poles.hpp"
#include "analysis/statespace/state_space.hpp"

namespace delaylmi::analysis::statespace {

RankReport numerical_rank(const Eigen::MatrixXd& M, double tolerance) {
  detail::require_finite(M, "numerical_rank", "matrix");
  RankReport r;
  if (M.size() == 0) return r;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  r.singular_values = svd.singularValues();
  const double s1 = r.singular_values(0);
  r.tolerance = tolerance >= 0 ? tolerance
                               : static_cast<double>(std::max(M.rows(), M.cols())) *
                                     std::numeric_limits<double>::epsilon() * s1;
  r.rank = (r.singular_values.array() > r.tolerance).count();
  const double sk = r.singular_values(r.singular_values.size() - 1);
  r.condition_number = sk > 0 ? s1 / sk : std::numeric_limits<double>::infinity();
  return r;
}

Eigen::MatrixXd controllability_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  detail::require_square(A, "controllability_matrix", "A");
  detail::require_finite(A, "controllability_matrix", "A");
  detail::require_shape(B, A.rows(), B.cols(), "controllability_matrix", "B");
  detail::require_finite(B, "controllability_matrix", "B");
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd Co(n, n * m);
  Co.leftCols(m) = B;
  for (Eigen::Index k = 1; k < n; ++k) {
    Co.middleCols(k * m, m) = A * Co.middleCols((k - 1) * m, m);
    if (!Co.middleCols(k * m, m).allFinite()) {
      throw StateSpaceError(fmt::format(
          "controllability_matrix: A^{} B overflows double precision (|A| up to {:g}, n = {}); "
          "rescale the model's units",
          k,
          A.cwiseAbs().maxCoeff(),
          n));
    }
  }
  return Co;
}

Eigen::MatrixXd observability_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  detail::require_square(A, "observability_matrix", "A");
  detail::require_shape(C, C.rows(), A.rows(), "observability_matrix", "C");
  return controllability_matrix(A.transpose(), C.transpose()).transpose();
}

std::vector<std::complex<double>> uncontrollable_modes(const Eigen::MatrixXd& A,
                                                       const Eigen::MatrixXd& B,
                                                       bool only_unstable) {
  detail::require_square(A, "uncontrollable_modes", "A");
  detail::require_shape(B, A.rows(), B.cols(), "uncontrollable_modes", "B");
  const Eigen::Index n = A.rows(), m = B.cols();
  const double scale = std::sqrt(A.squaredNorm() + B.squaredNorm());
  const double tol = 1e3 * static_cast<double>(n) * std::numeric_limits<double>::epsilon() * scale;
  const double unstable_tol = 1e-10 * A.norm();
  std::vector<std::complex<double>> out;
  for (const auto& lambda : eigenvalues(A)) {
    if (only_unstable && lambda.real() < -unstable_tol) continue;
    Eigen::MatrixXcd pbh(n, n + m);
    pbh.leftCols(n) = A.cast<std::complex<double>>();
    pbh.leftCols(n).diagonal().array() -= lambda;
    pbh.rightCols(m) = B.cast<std::complex<double>>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pbh);
    if (svd.singularValues()(n - 1) <= tol) out.push_back(lambda);
  }
  return out;
}

}  // namespace delaylmi::analysis::statespace
