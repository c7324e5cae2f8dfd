#include "analysis/statespace/lqr.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <fmt/core.h>

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/poles.hpp"
#include "analysis/statespace/state_space.hpp"
#include "analysis/statespace/structure.hpp"

namespace delaylmi::analysis::statespace {
namespace {

using Complex = std::complex<double>;

// Swaps the adjacent diagonal entries k, k+1 of the upper-triangular T in T = Uᴴ H U by one
// Givens rotation G whose first column is the eigenvector [t₁₂, t₂₂ − t₁₁] of the 2×2 block
// for t₂₂ (as LAPACK ztrexc).
void swap_adjacent(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, Eigen::Index k) {
  const Complex t11 = T(k, k), t22 = T(k + 1, k + 1), t12 = T(k, k + 1);
  Complex v1 = t12, v2 = t22 - t11;
  const double norm = std::sqrt(std::norm(v1) + std::norm(v2));
  if (norm == 0) return;  // equal eigenvalues with a zero coupling: nothing to swap
  v1 /= norm;
  v2 /= norm;
  Eigen::Matrix2cd G;
  G << v1, -std::conj(v2), v2, std::conj(v1);
  T.middleRows(k, 2) = G.adjoint() * T.middleRows(k, 2);
  T.middleCols(k, 2) = T.middleCols(k, 2) * G;
  U.middleCols(k, 2) = U.middleCols(k, 2) * G;
  T(k + 1, k) = 0;
}

std::string format_pole(Complex p) { return fmt::format("{}{:+}i", p.real(), p.imag()); }

}  // namespace

LqrResult lqr(const Eigen::MatrixXd& A,
              const Eigen::MatrixXd& B,
              const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R) {
  constexpr std::string_view kWhere = "lqr";
  detail::require_square(A, kWhere, "A");
  detail::require_finite(A, kWhere, "A");
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() == 0) {
    throw StateSpaceError(fmt::format(
        "lqr: B is {}x{}, expected {} rows (as A) and at least one column", B.rows(), B.cols(), n));
  }
  detail::require_finite(B, kWhere, "B");
  const Eigen::Index m = B.cols();
  detail::require_shape(Q, n, n, kWhere, "Q");
  detail::require_shape(R, m, m, kWhere, "R");
  detail::require_finite(Q, kWhere, "Q");
  detail::require_finite(R, kWhere, "R");
  detail::require_symmetric(Q, kWhere, "Q");
  detail::require_symmetric(R, kWhere, "R");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eq(Q, Eigen::EigenvaluesOnly);
  const double qmin = eq.eigenvalues()(0);
  if (!(qmin >= -1e-12 * (1 + Q.norm()))) {
    throw StateSpaceError(
        fmt::format("lqr: Q is not positive semidefinite (smallest eigenvalue {:.6g})", qmin));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(R, Eigen::EigenvaluesOnly);
  const double rmin = er.eigenvalues()(0);
  if (!(rmin > 1e-12 * R.norm())) {
    throw StateSpaceError(fmt::format(
        "lqr: R is not positive definite (smallest eigenvalue {:.6g}); every input needs a "
        "positive weight",
        rmin));
  }
  const auto unstable = uncontrollable_modes(A, B, /*only_unstable=*/true);
  if (!unstable.empty()) {
    throw StateSpaceError(fmt::format(
        "lqr: the pair (A, B) is not stabilisable: mode {} (Re >= 0) is uncontrollable, so no "
        "gain makes A - BK stable",
        format_pole(unstable.front())));
  }

  const Eigen::LLT<Eigen::MatrixXd> rllt(R);
  const Eigen::MatrixXd RinvBt = rllt.solve(B.transpose());
  const Eigen::MatrixXd G = B * RinvBt;  // B R⁻¹ Bᵀ
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  const double hnorm = H.norm();

  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(H.cast<Complex>());
  if (schur.info() != Eigen::Success) {
    throw StateSpaceError("lqr: the complex Schur iteration on the Hamiltonian did not converge");
  }
  Eigen::MatrixXcd T = schur.matrixT();
  Eigen::MatrixXcd U = schur.matrixU();
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (!(std::abs(T(i, i).real()) > 1e-10 * hnorm)) {
      throw StateSpaceError(fmt::format(
          "lqr: the Hamiltonian has the eigenvalue {} on the imaginary axis: some mode of A on "
          "the axis is not detectable through Q, so no stabilising solution exists",
          format_pole(T(i, i))));
    }
  }
  // Bubble the stable eigenvalues (Re < 0) to the leading n positions.
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    for (Eigen::Index k = 2 * n - 2; k >= i; --k) {
      if (T(k, k).real() > 0 && T(k + 1, k + 1).real() < 0) swap_adjacent(T, U, k);
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(T(i, i).real() < 0)) {
      throw StateSpaceError("lqr: the Hamiltonian does not have n stable eigenvalues");
    }
  }
  const Eigen::MatrixXcd U11 = U.topLeftCorner(n, n), U21 = U.bottomLeftCorner(n, n);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(U11);
  const auto& s = svd.singularValues();
  LqrResult r;
  r.u11_condition = s(n - 1) > 0 ? s(0) / s(n - 1) : std::numeric_limits<double>::infinity();
  if (!(r.u11_condition < 1e12)) {
    throw StateSpaceError(fmt::format(
        "lqr: the stable invariant subspace is not a graph (cond(U11) = {:.3g}); (A, B) is not "
        "stabilisable or (Q, A) not detectable",
        r.u11_condition));
  }
  // P U₁₁ = U₂₁  ⇔  U₁₁ᵀ Pᵀ = U₂₁ᵀ.
  const Eigen::MatrixXcd Pc = U11.transpose().partialPivLu().solve(U21.transpose()).transpose();
  Eigen::MatrixXd P = Pc.real();
  P = 0.5 * (P + P.transpose()).eval();
  r.P = P;
  r.K = rllt.solve(B.transpose() * P);
  const Eigen::MatrixXd AtP = A.transpose() * P, PA = P * A, PGP = P * G * P;
  const Eigen::MatrixXd residual = AtP + PA - PGP + Q;
  const double denom = AtP.norm() + PA.norm() + PGP.norm() + Q.norm();
  r.riccati_residual_rel = denom > 0 ? residual.norm() / denom : residual.norm();
  r.closed_loop_detail = eigenvalues_with_condition(A - B * r.K);
  r.closed_loop = values(r.closed_loop_detail);
  return r;
}

}  // namespace delaylmi::analysis::statespace
