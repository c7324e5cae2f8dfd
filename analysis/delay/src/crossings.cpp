// The exact crossing analysis of analysis/delay/crossings.hpp.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <analysis/delay/crossings.hpp>

namespace delaylmi::analysis::delay {
namespace {

using cd = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
constexpr double kTwoPi = 2 * std::numbers::pi;

MatrixXd kron(const MatrixXd& X, const MatrixXd& Y) {
  MatrixXd K(X.rows() * Y.rows(), X.cols() * Y.cols());
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j)
      K.block(i * Y.rows(), j * Y.cols(), Y.rows(), Y.cols()) = X(i, j) * Y;
  return K;
}

double wrap_phase(double a) {
  double t = std::fmod(a, kTwoPi);
  if (t < 0) t += kTwoPi;
  if (t >= kTwoPi) t -= kTwoPi;
  return t;
}

// The delays as integer multiples of one base delay: h_i = c·k_i·τ (τ = 1 and k = 1 for one
// delay, whose nominal value is not used). Terms with nominal 0 are part of A.
struct Commensurate {
  MatrixXd A;                         // A plus the terms without delay
  std::vector<std::pair<int, MatrixXd>> terms;  // (k_i ≥ 1, A_i)
  double tau = 1;
  int degree = 1;  // max k_i
};

// M(jω, θ) = jωI − A − Σ A_i e^{−j k_i θ} (θ = ωcτ mod 2π).
MatrixXcd characteristic(const Commensurate& sys, double omega, double theta) {
  const Index n = sys.A.rows();
  MatrixXcd M = cd(0, omega) * MatrixXcd::Identity(n, n);
  M -= sys.A.cast<cd>();
  for (const auto& [k, Ai] : sys.terms) M -= std::exp(cd(0, -k * theta)) * Ai.cast<cd>();
  return M;
}

double sigma_min(const MatrixXcd& M) {
  return Eigen::JacobiSVD<MatrixXcd>(M).singularValues().minCoeff();
}

// Newton's method on det M(jω, θ) = 0 in the two real unknowns (ω, θ): with g_x = tr(M⁻¹∂M/∂x),
// the step solves g_ω dω + g_θ dθ = −1 (real and imaginary parts). Keeps the start if it does
// not improve σmin.
void refine(const Commensurate& sys, double& omega, double& theta) {
  const Index n = sys.A.rows();
  double w = omega, t = theta;
  const double start = sigma_min(characteristic(sys, omega, theta));
  for (int it = 0; it < 30; ++it) {
    const MatrixXcd M = characteristic(sys, w, t);
    const Eigen::PartialPivLU<MatrixXcd> lu(M);
    MatrixXcd dM_dt = MatrixXcd::Zero(n, n);  // ∂M/∂θ = Σ j k_i A_i e^{−j k_i θ}
    for (const auto& [k, Ai] : sys.terms) dM_dt += cd(0, k) * std::exp(cd(0, -k * t)) * Ai.cast<cd>();
    const cd g_w = lu.solve(cd(0, 1) * MatrixXcd::Identity(n, n)).trace();
    const cd g_t = lu.solve(dM_dt).trace();
    Eigen::Matrix2d J;
    J << g_w.real(), g_t.real(), g_w.imag(), g_t.imag();
    const Eigen::Vector2d d = J.fullPivLu().solve(Eigen::Vector2d(-1, 0));
    if (!d.allFinite()) break;
    w += d(0);
    t += d(1);
    if (std::abs(d(0)) <= 1e-15 * (1 + std::abs(w)) && std::abs(d(1)) <= 1e-15) break;
  }
  if (std::isfinite(w) && w > 0 && std::isfinite(t) &&
      sigma_min(characteristic(sys, w, wrap_phase(t))) <= start) {
    omega = w;
    theta = wrap_phase(t);
  }
}

struct Family {
  double omega = 0;
  double theta = 0;  // [0, 2π)
  int multiplicity = 1;
};

double phase_distance(double a, double b) {
  const double d = std::abs(wrap_phase(a - b));
  return std::min(d, kTwoPi - d);
}

// The frequencies ω > 0 and phases θ at which jω is a root for c ≡ θ/(ωτ) (mod 2π/(ωτ)).
// jω is an eigenvalue of A(z) = A + Σ A_i z^{k_i} with z = e^{−jθ} on the unit circle, and −jω
// one of A(1/z), so A(z) ⊕ A(1/z) is singular: P(z) = Σ_d C_d z^d with
// C_q = A ⊗ I + I ⊗ A, C_{q+k_i} += A_i ⊗ I, C_{q−k_i} += I ⊗ A_i (q the degree), a matrix
// polynomial of degree 2q and size n², linearised to a 2q·n² generalised eigenproblem
// (companion form; Eigen's QZ, so a singular leading matrix only gives infinite eigenvalues).
std::vector<Family> families(const Commensurate& sys, const ExactSettings& st,
                             bool& singular_pencil) {
  const MatrixXd& A = sys.A;
  const Index n = A.rows(), m = n * n;
  const int q = sys.degree, D = 2 * q;
  const MatrixXd I = MatrixXd::Identity(n, n);
  std::vector<MatrixXd> C(static_cast<std::size_t>(D + 1), MatrixXd::Zero(m, m));
  C[static_cast<std::size_t>(q)] = kron(A, I) + kron(I, A);
  for (const auto& [k, Ai] : sys.terms) {
    C[static_cast<std::size_t>(q + k)] += kron(Ai, I);
    C[static_cast<std::size_t>(q - k)] += kron(I, Ai);
  }
  // x = [v; zv; …; z^{D−1}v]: z·x_d = x_{d+1} (d < D − 1), z·C_D x_{D−1} = −Σ_{d<D} C_d x_d.
  MatrixXd L = MatrixXd::Zero(D * m, D * m), R = MatrixXd::Identity(D * m, D * m);
  for (int d = 0; d + 1 < D; ++d) L.block(d * m, (d + 1) * m, m, m).setIdentity();
  for (int d = 0; d < D; ++d) L.block((D - 1) * m, d * m, m, m) = -C[static_cast<std::size_t>(d)];
  R.bottomRightCorner(m, m) = C[static_cast<std::size_t>(D)];
  const Eigen::GeneralizedEigenSolver<MatrixXd> ges(L, R, false);
  const double scale = 1 + L.norm() + R.norm();
  std::vector<Family> out;
  singular_pencil = false;
  for (Index k = 0; k < D * m; ++k) {
    const cd alpha = ges.alphas()(k);
    const double beta = ges.betas()(k);
    if (std::abs(alpha) <= 1e-13 * scale && std::abs(beta) <= 1e-13 * scale) {
      singular_pencil = true;
      continue;
    }
    if (std::abs(beta) <= 1e-14 * std::abs(alpha)) continue;  // infinite eigenvalue
    cd z = alpha / beta;
    if (!(std::abs(std::abs(z) - 1) <= st.unit_circle_tolerance)) continue;
    z /= std::abs(z);
    MatrixXcd Az = A.cast<cd>();
    for (const auto& [ki, Ai] : sys.terms) Az += std::pow(z, ki) * Ai.cast<cd>();
    const Eigen::VectorXcd lam = Eigen::ComplexEigenSolver<MatrixXcd>(Az, false).eigenvalues();
    for (Index i = 0; i < lam.size(); ++i) {
      const double tol = st.axis_tolerance * (1 + std::abs(lam(i)));
      if (!(std::abs(lam(i).real()) <= tol) || !(lam(i).imag() > tol)) continue;
      Family f{lam(i).imag(), wrap_phase(-std::arg(z)), 0};
      for (Index j = 0; j < lam.size(); ++j) {
        if (std::abs(lam(j) - cd(0, f.omega)) <= 1e3 * tol) ++f.multiplicity;
      }
      refine(sys, f.omega, f.theta);
      const auto same = std::find_if(out.begin(), out.end(), [&](const Family& g) {
        return std::abs(g.omega - f.omega) <= 1e-6 * (1 + f.omega) &&
               phase_distance(g.theta, f.theta) <= 1e-6;
      });
      if (same == out.end()) {
        out.push_back(f);
      } else {
        same->multiplicity = std::max(same->multiplicity, f.multiplicity);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Family& a, const Family& b) {
    return a.omega < b.omega;
  });
  return out;
}

// Re ds/dc at s = jω, scale c: ds/dc = −s v*(Σ k_i τ E_i)u / (v*(I + Σ h_i E_i)u),
// E_i = A_i e^{−s h_i}, h_i = c k_i τ; u, v the right and left null vectors of M.
double crossing_rate(const Commensurate& sys, double omega, double theta, double c) {
  const Index n = sys.A.rows();
  const MatrixXcd M = characteristic(sys, omega, theta);
  const Eigen::JacobiSVD<MatrixXcd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXcd u = svd.matrixV().col(n - 1);
  const Eigen::VectorXcd v = svd.matrixU().col(n - 1);
  MatrixXcd dM_dc = MatrixXcd::Zero(n, n), dM_ds = MatrixXcd::Identity(n, n);
  for (const auto& [k, Ai] : sys.terms) {
    const MatrixXcd E = std::exp(cd(0, -k * theta)) * Ai.cast<cd>();
    dM_dc += (k * sys.tau) * E;
    dM_ds += (c * k * sys.tau) * E;
  }
  const cd s(0, omega);
  const cd num = -s * v.dot(dM_dc * u);  // dot() conjugates its first argument: v*·(E u)
  const cd den = v.dot(dM_ds * u);
  return (num / den).real();
}

// The base delay τ and the multiples k_i of the nominal delays (one delay: τ = 1, k = 1), or
// nullopt when the ratios are not integers up to max_degree (within 1e-9 relative).
std::optional<Commensurate> commensurate(const LinearDelaySystem& system, int max_degree) {
  Commensurate c;
  c.A = system.A;
  if (system.delays.size() == 1) {
    c.terms.emplace_back(1, system.delays[0].matrix);
    return c;
  }
  double smallest = HUGE_VAL;
  for (const DelayTerm& d : system.delays) {
    if (d.nominal > 0) smallest = std::min(smallest, d.nominal);
  }
  for (int div = 1; div <= max_degree; ++div) {
    const double tau = smallest / div;
    bool fits = true;
    int degree = 1;
    for (const DelayTerm& d : system.delays) {
      const double k = std::round(d.nominal / tau);
      fits = fits && std::abs(d.nominal - k * tau) <= 1e-9 * d.nominal && k <= max_degree;
      degree = std::max(degree, static_cast<int>(k));
    }
    if (!fits) continue;
    c.tau = tau;
    c.degree = degree;
    for (const DelayTerm& d : system.delays) {
      const int k = static_cast<int>(std::round(d.nominal / tau));
      if (k == 0) {
        c.A += d.matrix;
      } else {
        c.terms.emplace_back(k, d.matrix);
      }
    }
    return c;
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(CrossingDirection d) {
  switch (d) {
    case CrossingDirection::kDestabilising: return "destabilising";
    case CrossingDirection::kStabilising: return "stabilising";
    case CrossingDirection::kTangent: return "tangent";
  }
  return "?";
}

std::string to_string(ExactOutcome o) {
  switch (o) {
    case ExactOutcome::kDecided: return "decided";
    case ExactOutcome::kZeroRootAtAllDelays: return "zero_root_at_all_delays";
    case ExactOutcome::kSingularPencil: return "singular_pencil";
    case ExactOutcome::kMarginalAtZero: return "marginal_at_zero";
    case ExactOutcome::kIncommensurateDelays: return "incommensurate_delays";
    case ExactOutcome::kPencilTooLarge: return "pencil_too_large";
  }
  return "?";
}

void ExactSettings::validate() const {
  if (!(delay_cap >= 0) || !std::isfinite(delay_cap))
    throw InvalidDelaySystem(fmt::format("delay_cap = {}: expected a finite value ≥ 0", delay_cap));
  if (!(unit_circle_tolerance > 0) || !(axis_tolerance > 0))
    throw InvalidDelaySystem("exact analysis tolerances: expected values > 0");
  if (max_degree < 1 || max_pencil_order < 2)
    throw InvalidDelaySystem("exact analysis: expected max_degree ≥ 1 and max_pencil_order ≥ 2");
}

ExactReport exact_delay_analysis(const LinearDelaySystem& system, const ExactSettings& st) {
  system.validate();
  st.validate();
  ExactReport out;
  const std::optional<Commensurate> sys = commensurate(system, st.max_degree);
  if (!sys) {
    out.outcome = ExactOutcome::kIncommensurateDelays;
    out.note = fmt::format(
        "the nominal delays are not integer multiples of one delay up to {} times it: no exact "
        "margin is reported",
        st.max_degree);
    return out;
  }
  const Index pencil = 2 * sys->degree * system.order() * system.order();
  if (pencil > st.max_pencil_order) {
    out.outcome = ExactOutcome::kPencilTooLarge;
    out.note = fmt::format(
        "the delays are multiples up to {} of τ = {:.6g}: the pencil of order {} exceeds {}",
        sys->degree, sys->tau, pencil, st.max_pencil_order);
    return out;
  }
  const MatrixXd A0 = system.zero_delay_matrix();
  const Eigen::VectorXcd lam0 = Eigen::EigenSolver<MatrixXd>(A0, false).eigenvalues();
  for (Index i = 0; i < lam0.size(); ++i) {
    const double tol = st.axis_tolerance * (1 + std::abs(lam0(i)));
    if (std::abs(lam0(i)) <= tol) {
      out.outcome = ExactOutcome::kZeroRootAtAllDelays;
      out.note = "det(A + Σ A_i) = 0: s = 0 is a characteristic root for every delay";
      return out;
    }
    if (std::abs(lam0(i).real()) <= tol) {
      out.outcome = ExactOutcome::kMarginalAtZero;
      out.note = fmt::format("A + Σ A_i has the eigenvalue {:.6g}{:+.6g}j on the imaginary axis",
                             lam0(i).real(), lam0(i).imag());
      return out;
    }
    if (lam0(i).real() > 0) ++out.unstable_at_zero;
  }
  out.stable_at_zero = out.unstable_at_zero == 0;
  out.base_delay = sys->tau;
  for (const auto& [k, Ai] : sys->terms) out.multiples.push_back(k);
  bool singular = false;
  const std::vector<Family> fam = families(*sys, st, singular);
  if (singular) {
    out.outcome = ExactOutcome::kSingularPencil;
    out.note = "the pencil of A(z) ⊕ A(1/z) is singular: crossings not decided";
    return out;
  }
  for (const Family& f : fam) out.frequencies.push_back(f.omega);
  double cap = st.delay_cap;
  if (cap == 0) {
    for (const Family& f : fam) cap = std::max(cap, 10 * (f.theta + kTwoPi) / (f.omega * sys->tau));
  }
  out.delay_cap = cap;
  double scale = 1 + sys->A.norm();
  for (const auto& [k, Ai] : sys->terms) scale += Ai.norm();
  for (const Family& f : fam) {
    for (int k = 0;; ++k) {
      const double h = (f.theta + kTwoPi * k) / (f.omega * sys->tau);  // the scale c
      if (h > cap) break;
      if (h <= 1e-12) continue;  // θ = 0, k = 0 is h = 0, not a crossing
      Crossing c;
      c.delay = h;
      c.omega = f.omega;
      c.multiplicity = f.multiplicity;
      c.rate = crossing_rate(*sys, f.omega, f.theta, h);
      c.residual = sigma_min(characteristic(*sys, f.omega, f.theta)) / (scale + f.omega);
      const double tangent_tol = 1e-9 * (1 + f.omega);
      c.direction = c.rate > tangent_tol    ? CrossingDirection::kDestabilising
                    : c.rate < -tangent_tol ? CrossingDirection::kStabilising
                                            : CrossingDirection::kTangent;
      out.crossings.push_back(c);
    }
  }
  std::sort(out.crossings.begin(), out.crossings.end(),
            [](const Crossing& a, const Crossing& b) { return a.delay < b.delay; });
  // Walk the crossings: the number of roots in Re s > 0 changes by direction × multiplicity.
  int count = out.unstable_at_zero;
  double open = count == 0 ? 0.0 : -1.0;  // start of the open interval; −1: none
  for (std::size_t i = 0; i < out.crossings.size();) {
    const double h = out.crossings[i].delay;
    int change = 0;
    std::size_t j = i;
    for (; j < out.crossings.size() && out.crossings[j].delay <= h * (1 + 1e-9); ++j) {
      const Crossing& c = out.crossings[j];
      if (c.direction == CrossingDirection::kDestabilising) change += 2 * c.multiplicity;
      if (c.direction == CrossingDirection::kStabilising) change -= 2 * c.multiplicity;
    }
    const int before = count;
    count += change;
    if (count < 0) {
      out.note = fmt::format(
          "the root count became negative at h = {:.6g} (a crossing was missed or misjudged); "
          "the intervals are not reliable",
          h);
      count = 0;
    }
    if (before == 0 && count > 0 && open >= 0) {
      out.stability_intervals.push_back({open, h});
      open = -1;
    } else if (before > 0 && count == 0) {
      open = h;
    }
    i = j;
  }
  if (open >= 0) {
    out.stability_intervals.push_back(
        {open, out.crossings.empty() ? std::nullopt : std::optional<double>(cap)});
    if (!out.crossings.empty()) {
      out.note = fmt::format("stable at the cap h = {:.6g}; not analysed beyond it", cap);
    }
  }
  out.delay_independent = out.stable_at_zero && out.crossings.empty();
  if (out.stable_at_zero && !out.stability_intervals.empty() &&
      out.stability_intervals.front().lower == 0 && !out.crossings.empty()) {
    out.delay_margin = out.stability_intervals.front().upper;
  }
  return out;
}

}  // namespace delaylmi::analysis::delay
