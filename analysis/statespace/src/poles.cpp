#include "analysis/statespace/poles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fmt/core.h>

#include "analysis/statespace/error.hpp"
#include "analysis/statespace/state_space.hpp"

#ifdef EIGEN_USE_BLAS
// LAPACK (OpenBLAS): the balanced nonsymmetric eigensolver with reciprocal condition numbers
// (gfortran ABI: the lengths of the four character arguments).
extern "C" void dgeevx_(const char* balanc,
                        const char* jobvl,
                        const char* jobvr,
                        const char* sense,
                        const int* n,
                        double* a,
                        const int* lda,
                        double* wr,
                        double* wi,
                        double* vl,
                        const int* ldvl,
                        double* vr,
                        const int* ldvr,
                        int* ilo,
                        int* ihi,
                        double* scale,
                        double* abnrm,
                        double* rconde,
                        double* rcondv,
                        double* work,
                        const int* lwork,
                        int* iwork,
                        int* info,
                        std::size_t balanc_len,
                        std::size_t jobvl_len,
                        std::size_t jobvr_len,
                        std::size_t sense_len);
#endif

namespace delaylmi::analysis::statespace {
namespace {

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

bool pole_less(Complex a, Complex b) {
  if (a.real() != b.real()) return a.real() < b.real();
  return a.imag() < b.imag();
}

#ifdef EIGEN_USE_BLAS

double inverse_or_inf(double rcond) {
  return rcond > 0 ? std::max(1.0, 1 / rcond) : std::numeric_limits<double>::infinity();
}

std::vector<Eigenvalue> compute(const Eigen::MatrixXd& M) {
  if (M.rows() > std::numeric_limits<int>::max() / 4) {
    throw StateSpaceError(
        fmt::format("eigenvalues: a {}x{} matrix is too large for LAPACK", M.rows(), M.cols()));
  }
  const int n = static_cast<int>(M.rows());
  Eigen::MatrixXd a = M;
  std::vector<double> wr(n), wi(n), vl(static_cast<std::size_t>(n) * n),
      vr(static_cast<std::size_t>(n) * n), scale(n), rconde(n), rcondv(n);
  std::vector<int> iwork(std::max(1, 2 * n - 2));
  int ilo = 0, ihi = 0, info = 0, lwork = -1;
  double abnrm = 0, query = 0;
  const auto call = [&](double* work) {
    dgeevx_("B",
            "V",
            "V",
            "E",
            &n,
            a.data(),
            &n,
            wr.data(),
            wi.data(),
            vl.data(),
            &n,
            vr.data(),
            &n,
            &ilo,
            &ihi,
            scale.data(),
            &abnrm,
            rconde.data(),
            rcondv.data(),
            work,
            &lwork,
            iwork.data(),
            &info,
            1,
            1,
            1,
            1);
  };
  call(&query);
  lwork = std::max(1, static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  if (info == 0) call(work.data());
  if (info != 0) {
    throw std::runtime_error(fmt::format(
        "eigenvalues: the QR iteration did not converge for a {}x{} matrix (LAPACK dgeevx info "
        "= {})",
        n,
        n,
        info));
  }
  std::vector<Eigenvalue> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out[k].value = Complex(wr[k], wi[k]);
    out[k].condition = inverse_or_inf(rconde[k]);
    out[k].error_bound = kEps * abnrm * out[k].condition;
  }
  return out;
}

#else  // Eigen only (the sanitizer build): the same balancing, then Eigen's real Schur solver.

// Diagonal similarity D⁻¹MD equalising the 1-norms of row and column i (LAPACK dgebal, 'S').
void balance(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  constexpr double kRadix = 2;
  for (bool converged = false; !converged;) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).lpNorm<1>() - std::abs(A(i, i));
      double r = A.row(i).lpNorm<1>() - std::abs(A(i, i));
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1;
      while (c < r / kRadix) f *= kRadix, c *= kRadix * kRadix;
      while (c >= r * kRadix) f /= kRadix, c /= kRadix * kRadix;
      if ((c + r) / f < 0.95 * s) {
        converged = false;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
}

std::vector<Eigenvalue> compute(const Eigen::MatrixXd& M) {
  Eigen::MatrixXd B = M;
  balance(B);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(B, /*computeEigenvectors=*/true);
  if (es.info() != Eigen::Success) {
    throw std::runtime_error(fmt::format(
        "eigenvalues: the QR iteration did not converge for a {}x{} matrix", M.rows(), M.cols()));
  }
  const Eigen::MatrixXcd V = es.eigenvectors();  // unit columns
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  const bool invertible = lu.isInvertible() && lu.rcond() > kEps;
  const Eigen::MatrixXcd W = invertible ? Eigen::MatrixXcd(lu.inverse()) : Eigen::MatrixXcd();
  const double norm = B.cwiseAbs().colwise().sum().maxCoeff();
  std::vector<Eigenvalue> out(static_cast<std::size_t>(M.rows()));
  for (Eigen::Index j = 0; j < M.rows(); ++j) {
    auto& e = out[static_cast<std::size_t>(j)];
    e.value = es.eigenvalues()(j);
    // Row j of V⁻¹ is yⱼᴴ scaled so that yⱼᴴxⱼ = 1: κ = ‖xⱼ‖‖yⱼ‖ / |yⱼᴴxⱼ| = ‖row j‖.
    e.condition =
        invertible ? std::max(1.0, W.row(j).norm()) : std::numeric_limits<double>::infinity();
    e.error_bound = kEps * norm * e.condition;
  }
  return out;
}

#endif

}  // namespace

void sort_poles(std::vector<std::complex<double>>& poles) {
  std::sort(poles.begin(), poles.end(), pole_less);
}

std::vector<Eigenvalue> eigenvalues_with_condition(const Eigen::MatrixXd& M) {
  detail::require_square(M, "eigenvalues", "matrix");
  detail::require_finite(M, "eigenvalues", "matrix");
  std::vector<Eigenvalue> out = compute(M);
  std::stable_sort(out.begin(), out.end(), [](const Eigenvalue& a, const Eigenvalue& b) {
    return pole_less(a.value, b.value);
  });
  return out;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& M) {
  return values(eigenvalues_with_condition(M));
}

std::vector<double> conditions(const std::vector<Eigenvalue>& e) {
  std::vector<double> out;
  out.reserve(e.size());
  for (const auto& x : e) out.push_back(x.condition);
  return out;
}

std::vector<std::complex<double>> values(const std::vector<Eigenvalue>& e) {
  std::vector<std::complex<double>> out;
  out.reserve(e.size());
  for (const auto& x : e) out.push_back(x.value);
  return out;
}

PoleInfo pole_info(std::complex<double> p) {
  PoleInfo info;
  info.pole = p;
  info.natural_frequency = std::abs(p);
  // ζ = −cos∠p; for p = 0 the angle is 0, so ζ = −1 (MATLAB damp).
  info.damping = info.natural_frequency > 0 ? -p.real() / info.natural_frequency : -1.0;
  info.time_constant = p.real() != 0 ? -1.0 / p.real() : std::numeric_limits<double>::infinity();
  return info;
}

std::optional<std::complex<double>> nearest_upper_pole(
    const std::vector<std::complex<double>>& poles, std::complex<double> target) {
  std::optional<std::complex<double>> best;
  for (const auto& p : poles) {
    if (p.imag() < 0) continue;
    if (!best || std::abs(p - target) < std::abs(*best - target)) best = p;
  }
  return best;
}

std::vector<PoleInfo> damp(const Eigen::MatrixXd& A) {
  std::vector<PoleInfo> out;
  for (const auto& p : eigenvalues(A)) out.push_back(pole_info(p));
  return out;
}

}  // namespace delaylmi::analysis::statespace
