// The H∞ norm of G(s) = C (sI − A)⁻¹ B + D by the bounded-real lemma: the smallest γ with
//
//   P ≻ 0,   [ AᵀP + PA + CᵀC    PB + CᵀD  ]
//            [ BᵀP + DᵀC         DᵀD − γ²I ]  ⪯ 0,
//
// solved for t = γ² with delaylmi's LMI layer, then compared with the largest singular value of
// G(jω) on a frequency grid (a lower bound that approaches the norm as the grid refines).
//
// Usage: hinf_norm [zeta]   — the system is a mass-spring-damper ẍ + 2ζẋ + x = u, y = x, whose
// norm is 1 / (2ζ √(1 − ζ²)) for ζ < 1/√2. Exit code 0 when the LMI and the sweep agree.
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Dense>

#include <lmi/problem.hpp>
#include <lmi/solve.hpp>

namespace lmi = delaylmi::lmi;

namespace {

double frequency_sweep_norm(const Eigen::MatrixXd& A,
                            const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& C,
                            const Eigen::MatrixXd& D) {
  const Eigen::Index n = A.rows();
  double best = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double w = std::pow(10.0, -3.0 + 6.0 * k / 20000.0);
    const Eigen::MatrixXcd resolvent =
        (std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(n, n) -
         A.cast<std::complex<double>>())
            .inverse();
    const Eigen::MatrixXcd G =
        C.cast<std::complex<double>>() * resolvent * B.cast<std::complex<double>>() +
        D.cast<std::complex<double>>();
    best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(G).singularValues()(0));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const double zeta = argc > 1 ? std::atof(argv[1]) : 0.1;
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -1, -2 * zeta;
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  const Eigen::MatrixXd C = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  const Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 1);

  lmi::Problem p;
  const auto P = p.symmetric(2, "P");
  const auto t = p.scalar("t");  // γ²
  p.add("P_positive", P > 0);
  // Eigen expressions (products, transposes) enter the LMI layer as they are.
  p.add(
      "bounded_real",
      lmi::block_matrix({{A.transpose() * P + P * A + C.transpose() * C, P * B + C.transpose() * D},
                         {lmi::star, D.transpose() * D - lmi::times_identity(t, 1)}}) <= 0);
  p.minimize(t);
  const lmi::Result r = lmi::solve(p);
  if (!r.ok()) {
    std::fprintf(stderr,
                 "hinf_norm: the LMI was not solved: %s (%s)\n",
                 lmi::to_string(r.status).c_str(),
                 r.message.c_str());
    return 1;
  }
  const double gamma = std::sqrt(*r.objective);
  const double sweep = frequency_sweep_norm(A, B, C, D);
  const double exact = zeta < std::sqrt(0.5) ? 1 / (2 * zeta * std::sqrt(1 - zeta * zeta)) : 1.0;
  std::printf(
      "H-infinity norm, zeta = %g\n  bounded-real LMI: %.8f (%s, worst slack %.2e)\n"
      "  frequency sweep: %.8f\n  closed form:     %.8f\n",
      zeta,
      gamma,
      lmi::to_string(r.status).c_str(),
      r.worst_slack(),
      sweep,
      exact);
  // The LMI's γ is an upper bound up to the solver's tolerance; the sweep a lower bound.
  const bool agree = std::abs(gamma - exact) <= 1e-5 * exact && sweep <= gamma * (1 + 1e-6) &&
                     sweep >= gamma * (1 - 1e-4);
  return agree ? 0 : 1;
}
