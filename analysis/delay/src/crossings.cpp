// The exact crossing analysis of analysis/delay/crossings.hpp.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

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

// M(jω, θ) = jωI − A − Ad e^{−jθ} (θ = ωh mod 2π).
MatrixXcd characteristic(const MatrixXd& A, const MatrixXd& Ad, double omega, double theta) {
  const Index n = A.rows();
  MatrixXcd M = cd(0, omega) * MatrixXcd::Identity(n, n);
  M -= A.cast<cd>();
  M -= std::exp(cd(0, -theta)) * Ad.cast<cd>();
  return M;
}

double sigma_min(const MatrixXcd& M) {
  return Eigen::JacobiSVD<MatrixXcd>(M).singularValues().minCoeff();
}

// Newton's method on det M(jω, θ) = 0 in the two real unknowns (ω, θ): with g_x = tr(M⁻¹∂M/∂x),
// the step solves g_ω dω + g_θ dθ = −1 (real and imaginary parts). Keeps the start if it does
// not improve σmin.
void refine(const MatrixXd& A, const MatrixXd& Ad, double& omega, double& theta) {
  const Index n = A.rows();
  double w = omega, t = theta;
  const double start = sigma_min(characteristic(A, Ad, omega, theta));
  for (int it = 0; it < 30; ++it) {
    const MatrixXcd M = characteristic(A, Ad, w, t);
    const Eigen::PartialPivLU<MatrixXcd> lu(M);
    const cd g_w = lu.solve(cd(0, 1) * MatrixXcd::Identity(n, n)).trace();
    const cd g_t = lu.solve(cd(0, 1) * std::exp(cd(0, -t)) * Ad.cast<cd>()).trace();
    Eigen::Matrix2d J;
    J << g_w.real(), g_t.real(), g_w.imag(), g_t.imag();
    const Eigen::Vector2d d = J.fullPivLu().solve(Eigen::Vector2d(-1, 0));
    if (!d.allFinite()) break;
    w += d(0);
    t += d(1);
    if (std::abs(d(0)) <= 1e-15 * (1 + std::abs(w)) && std::abs(d(1)) <= 1e-15) break;
  }
  if (std::isfinite(w) && w > 0 && std::isfinite(t) &&
      sigma_min(characteristic(A, Ad, w, wrap_phase(t))) <= start) {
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

// The frequencies ω > 0 and phases θ at which jω is a root for h ≡ θ/ω (mod 2π/ω).
std::vector<Family> families(const MatrixXd& A, const MatrixXd& Ad, const ExactSettings& st,
                             bool& singular_pencil) {
  const Index n = A.rows(), m = n * n;
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd M2 = kron(Ad, I), M1 = kron(A, I) + kron(I, A), M0 = kron(I, Ad);
  MatrixXd L = MatrixXd::Zero(2 * m, 2 * m), R = MatrixXd::Zero(2 * m, 2 * m);
  L.topRightCorner(m, m).setIdentity();
  L.bottomLeftCorner(m, m) = -M0;
  L.bottomRightCorner(m, m) = -M1;
  R.topLeftCorner(m, m).setIdentity();
  R.bottomRightCorner(m, m) = M2;
  const Eigen::GeneralizedEigenSolver<MatrixXd> ges(L, R, false);
  const double scale = 1 + L.norm() + R.norm();
  std::vector<Family> out;
  singular_pencil = false;
  for (Index k = 0; k < 2 * m; ++k) {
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
    const Eigen::ComplexEigenSolver<MatrixXcd> es(A.cast<cd>() + z * Ad.cast<cd>(), false);
    const Eigen::VectorXcd lam = es.eigenvalues();
    for (Index i = 0; i < lam.size(); ++i) {
      const double tol = st.axis_tolerance * (1 + std::abs(lam(i)));
      if (!(std::abs(lam(i).real()) <= tol) || !(lam(i).imag() > tol)) continue;
      Family f{lam(i).imag(), wrap_phase(-std::arg(z)), 0};
      for (Index j = 0; j < lam.size(); ++j) {
        if (std::abs(lam(j) - cd(0, f.omega)) <= 1e3 * tol) ++f.multiplicity;
      }
      refine(A, Ad, f.omega, f.theta);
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

// Re ds/dh at s = jω, h: ds/dh = −s v*E u / (v*(I + hE)u), E = Ad e^{−sh}.
double crossing_rate(const MatrixXd& A, const MatrixXd& Ad, double omega, double theta, double h) {
  const Index n = A.rows();
  const MatrixXcd M = characteristic(A, Ad, omega, theta);
  const Eigen::JacobiSVD<MatrixXcd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXcd u = svd.matrixV().col(n - 1);
  const Eigen::VectorXcd v = svd.matrixU().col(n - 1);
  const MatrixXcd E = std::exp(cd(0, -theta)) * Ad.cast<cd>();
  const cd s(0, omega);
  const cd num = -s * v.dot(E * u);  // dot() conjugates its first argument: v*·(E u)
  const cd den = v.dot((MatrixXcd::Identity(n, n) + h * E) * u);
  return (num / den).real();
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
    case ExactOutcome::kSeveralDelays: return "several_delays";
  }
  return "?";
}

void ExactSettings::validate() const {
  if (!(delay_cap >= 0) || !std::isfinite(delay_cap))
    throw InvalidDelaySystem(fmt::format("delay_cap = {}: expected a finite value ≥ 0", delay_cap));
  if (!(unit_circle_tolerance > 0) || !(axis_tolerance > 0))
    throw InvalidDelaySystem("exact analysis tolerances: expected values > 0");
}

ExactReport exact_delay_analysis(const LinearDelaySystem& system, const ExactSettings& st) {
  system.validate();
  st.validate();
  if (system.delays.size() != 1) {
    ExactReport several;
    several.outcome = ExactOutcome::kSeveralDelays;
    several.note = fmt::format(
        "{} delays: the exact crossing analysis covers one delay; no exact margin is reported",
        system.delays.size());
    return several;
  }
  const MatrixXd& A = system.A;
  const MatrixXd& Ad = system.delays[0].matrix;
  ExactReport out;
  const Eigen::VectorXcd lam0 = Eigen::EigenSolver<MatrixXd>(A + Ad, false).eigenvalues();
  for (Index i = 0; i < lam0.size(); ++i) {
    const double tol = st.axis_tolerance * (1 + std::abs(lam0(i)));
    if (std::abs(lam0(i)) <= tol) {
      out.outcome = ExactOutcome::kZeroRootAtAllDelays;
      out.note = "det(A + Ad) = 0: s = 0 is a characteristic root for every delay";
      return out;
    }
    if (std::abs(lam0(i).real()) <= tol) {
      out.outcome = ExactOutcome::kMarginalAtZero;
      out.note = fmt::format("A + Ad has the eigenvalue {:.6g}{:+.6g}j on the imaginary axis",
                             lam0(i).real(), lam0(i).imag());
      return out;
    }
    if (lam0(i).real() > 0) ++out.unstable_at_zero;
  }
  out.stable_at_zero = out.unstable_at_zero == 0;
  bool singular = false;
  const std::vector<Family> fam = families(A, Ad, st, singular);
  if (singular) {
    out.outcome = ExactOutcome::kSingularPencil;
    out.note = "the pencil z²(Ad⊗I) + z(A⊕A) + I⊗Ad is singular: crossings not decided";
    return out;
  }
  for (const Family& f : fam) out.frequencies.push_back(f.omega);
  double cap = st.delay_cap;
  if (cap == 0) {
    for (const Family& f : fam) cap = std::max(cap, 10 * (f.theta + kTwoPi) / f.omega);
  }
  out.delay_cap = cap;
  const double scale = 1 + A.norm() + Ad.norm();
  for (const Family& f : fam) {
    for (int k = 0;; ++k) {
      const double h = (f.theta + kTwoPi * k) / f.omega;
      if (h > cap) break;
      if (h <= 1e-12) continue;  // θ = 0, k = 0 is h = 0, not a crossing
      Crossing c;
      c.delay = h;
      c.omega = f.omega;
      c.multiplicity = f.multiplicity;
      c.rate = crossing_rate(A, Ad, f.omega, f.theta, h);
      c.residual = sigma_min(characteristic(A, Ad, f.omega, f.theta)) / (scale + f.omega);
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
