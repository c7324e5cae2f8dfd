#pragma once
/// \file
/// Poles with MATLAB's conventions: sorted by (real part, imaginary part); damping
/// ζ = −cos∠p (so ζ = −1 for p = 0) and natural frequency ωn = |p| as `damp` prints them.
///
/// Eigenvalues are computed on the balanced matrix (diagonal similarity that equalises row and
/// column norms, Parlett–Reinsch), as LAPACK's dgeevx with BALANC = 'B' does: without it a
/// companion-like closed loop such as the one of a 20-state integrator chain loses every digit.
/// Each eigenvalue comes with its condition number κ = 1 / |yᴴx| (x, y unit right and left
/// eigenvectors of the balanced matrix) and the first-order error bound eps·‖M_bal‖₁·κ
/// (LAPACK Users' Guide §4.8).

#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Dense>

namespace delaylmi::analysis::statespace {

/// One pole and the quantities `damp` prints for it.
struct PoleInfo {
  std::complex<double> pole;
  double damping = 0;            // ζ = −Re p / |p|; −1 when p = 0 (MATLAB: −cos∠0)
  double natural_frequency = 0;  // ωn = |p| [rad/s]
  double time_constant = 0;      // τ = −1 / Re p [s]; +inf when Re p = 0
};

/// An eigenvalue with its sensitivity.
struct Eigenvalue {
  std::complex<double> value;
  double condition = 1;    // κ = 1/|yᴴx| ≥ 1; +inf for a defective (Jordan) eigenvalue
  double error_bound = 0;  // eps·‖M_bal‖₁·κ: first-order bound on |computed − exact|
};

/// Condition numbers above this are reported as ill-conditioned: the error bound then exceeds
/// ≈ 2e-10·‖M‖, and a perturbation of the data in its 10th digit moves the pole visibly.
inline constexpr double kIllConditioned = 1e6;

/// Sorts by real part, then imaginary part (ascending).
void sort_poles(std::vector<std::complex<double>>& poles);

/// Eigenvalues of a square matrix (balanced, real Schur form), sorted. Throws StateSpaceError if
/// M is not square or has a non-finite entry, std::runtime_error if the QR iteration fails.
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& M);

/// The same eigenvalues (same order) with condition numbers and error bounds.
std::vector<Eigenvalue> eigenvalues_with_condition(const Eigen::MatrixXd& M);

/// The condition numbers of `e`, in order (for results that keep the values separately).
std::vector<double> conditions(const std::vector<Eigenvalue>& e);
/// The values of `e`, in order.
std::vector<std::complex<double>> values(const std::vector<Eigenvalue>& e);

/// `damp(A)`: the sorted eigenvalues with ζ, ωn and τ.
std::vector<PoleInfo> damp(const Eigen::MatrixXd& A);

/// ζ, ωn, τ of a single pole.
PoleInfo pole_info(std::complex<double> p);

/// The pole of `poles` with Im ≥ 0 nearest to `target` (a printed pole is given with Im ≥ 0;
/// its conjugate is the other one); std::nullopt when no pole has Im ≥ 0.
std::optional<std::complex<double>> nearest_upper_pole(
    const std::vector<std::complex<double>>& poles, std::complex<double> target);

}  // namespace delaylmi::analysis::statespace
