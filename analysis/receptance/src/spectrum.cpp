#include "analysis/receptance/spectrum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include "analysis/receptance/invalid_input.hpp"
#include "check.hpp"

namespace delaylmi::analysis::receptance {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

// D(s) and D′(s) of the closed loop (docs/receptance.md §1, §4).
struct CharacteristicMatrix {
  const SecondOrderSystem& sys;
  const Delays& delays;
  Eigen::MatrixXcd BfT, BgT;

  CharacteristicMatrix(const SecondOrderSystem& system, const Delays& d, const Eigen::VectorXd& k)
      : sys(system), delays(d) {
    const Eigen::Index n = system.dofs();
    BfT = (system.B * k.head(n).transpose()).cast<cd>();
    BgT = (system.B * k.tail(n).transpose()).cast<cd>();
  }
  [[nodiscard]] Eigen::MatrixXcd D(cd s) const {
    return (s * s) * sys.M.cast<cd>() + s * sys.C.cast<cd>() + sys.K.cast<cd>() -
           (s * std::exp(-s * delays.tau_f)) * BfT - std::exp(-s * delays.tau_g) * BgT;
  }
  // D′ = 2sM + C − B fᵀ(1 − sτf)e^{−sτf} + B gᵀ τg e^{−sτg}
  [[nodiscard]] Eigen::MatrixXcd Dprime(cd s) const {
    return (2.0 * s) * sys.M.cast<cd>() + sys.C.cast<cd>() -
           ((1.0 - s * delays.tau_f) * std::exp(-s * delays.tau_f)) * BfT +
           (delays.tau_g * std::exp(-s * delays.tau_g)) * BgT;
  }
  [[nodiscard]] cd det(cd s) const {
    return Eigen::PartialPivLU<Eigen::MatrixXcd>(D(s)).determinant();
  }
};

// Trefethen, "Spectral Methods in MATLAB" (2000), program cheb: x_j = cos(jπ/N), D (N+1)².
Eigen::MatrixXd cheb(int N, Eigen::VectorXd& x) {
  x.resize(N + 1);
  for (int j = 0; j <= N; ++j) x(j) = std::cos(kPi * j / N);
  Eigen::MatrixXd D(N + 1, N + 1);
  const auto c = [N](int j) {
    return ((j == 0 || j == N) ? 2.0 : 1.0) * ((j % 2 == 0) ? 1.0 : -1.0);
  };
  for (int i = 0; i <= N; ++i) {
    double row = 0;
    for (int j = 0; j <= N; ++j) {
      if (i == j) continue;
      D(i, j) = c(i) / c(j) / (x(i) - x(j));
      row += D(i, j);
    }
    D(i, i) = -row;  // negative sum trick
  }
  return D;
}

// Lagrange basis values ℓ_j(t) on Chebyshev extremal nodes, barycentric formula (weights
// (−1)^j, halved at the ends: Berrut, Trefethen, SIAM Rev. 46 (2004) 501–517).
Eigen::VectorXd lagrange_at(const Eigen::VectorXd& x, double t) {
  const Eigen::Index N = x.size() - 1;
  Eigen::VectorXd l = Eigen::VectorXd::Zero(N + 1);
  for (Eigen::Index j = 0; j <= N; ++j) {
    if (t == x(j)) {
      l(j) = 1;
      return l;
    }
  }
  double sum = 0;
  for (Eigen::Index j = 0; j <= N; ++j) {
    const double w = ((j == 0 || j == N) ? 0.5 : 1.0) * ((j % 2 == 0) ? 1.0 : -1.0);
    l(j) = w / (t - x(j));
    sum += l(j);
  }
  return l / sum;
}

// Eigenvalues of the collocated infinitesimal generator (docs/receptance.md §4, step 1).
Eigen::VectorXcd generator_eigenvalues(const SecondOrderSystem& sys,
                                       const Delays& delays,
                                       const Eigen::VectorXd& k,
                                       int nodes) {
  const Eigen::Index n = sys.dofs(), m = 2 * n;
  const Eigen::LLT<Eigen::MatrixXd> llt(sys.M);
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(m, m), A1 = A0, A2 = A0;
  A0.topRightCorner(n, n).setIdentity();
  A0.bottomLeftCorner(n, n) = -llt.solve(sys.K);
  A0.bottomRightCorner(n, n) = -llt.solve(sys.C);
  const Eigen::VectorXd MiB = llt.solve(sys.B);
  A1.bottomRightCorner(n, n) = MiB * k.head(n).transpose();
  A2.bottomLeftCorner(n, n) = MiB * k.tail(n).transpose();
  const double tau = delays.max();
  if (!(tau > 0)) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(A0 + A1 + A2, false).eigenvalues();
  }
  Eigen::VectorXd x;
  const Eigen::MatrixXd Dn = cheb(nodes, x);
  // θ = τ(x − 1)/2, so θ = −τf is x = 1 − 2τf/τ.
  const Eigen::VectorXd lf = lagrange_at(x, 1 - 2 * delays.tau_f / tau);
  const Eigen::VectorXd lg = lagrange_at(x, 1 - 2 * delays.tau_g / tau);
  const Eigen::Index size = m * (nodes + 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size, size);
  for (int j = 0; j <= nodes; ++j) A.block(0, j * m, m, m) = A1 * lf(j) + A2 * lg(j);
  A.block(0, 0, m, m) += A0;
  for (int i = 1; i <= nodes; ++i) {
    for (int j = 0; j <= nodes; ++j) {
      A.block(i * m, j * m, m, m).diagonal().setConstant(2 / tau * Dn(i, j));
    }
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
}

// Newton on det D with Δs = 1 / tr(D⁻¹D′) (docs/receptance.md §4, step 2). nullopt if it fails
// to converge or wanders more than 5 % from its start.
std::optional<cd> newton(const CharacteristicMatrix& cm, cd s0, const SpectrumSettings& st) {
  cd s = s0;
  for (int it = 0; it < st.newton_max_iterations; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(cm.D(s));
    const cd tr = lu.solve(cm.Dprime(s)).trace();
    if (!std::isfinite(std::abs(tr)) || tr == cd(0, 0)) {
      return std::abs(lu.determinant()) == 0 ? std::optional<cd>(s) : std::nullopt;
    }
    const cd ds = 1.0 / tr;
    s -= ds;
    if (!std::isfinite(std::abs(s))) return std::nullopt;
    if (std::abs(ds) <= st.newton_tolerance * (1 + std::abs(s))) {
      if (std::abs(s - s0) > 0.05 * std::max(1.0, std::abs(s0))) return std::nullopt;
      return s;
    }
  }
  return std::nullopt;
}

void add_unique(std::vector<cd>& roots, cd s) {
  for (const cd r : roots) {
    if (std::abs(r - s) <= 1e-7 * (1 + std::abs(s))) return;
  }
  roots.push_back(s);
}

std::vector<cd> refined_roots(const CharacteristicMatrix& cm,
                              const Eigen::VectorXcd& candidates,
                              const SpectrumSettings& st,
                              double radius) {
  std::vector<cd> roots;
  for (const cd c : candidates) {
    // A margin left of σ: a candidate just outside may converge to a root just inside.
    if (c.real() < st.sigma - 1 - 0.05 * std::abs(c) || std::abs(c) > 1.5 * radius + 1) continue;
    const auto s = newton(cm, c, st);
    if (!s || !(s->real() > st.sigma)) continue;
    cd r = *s;
    if (std::abs(r.imag()) <= 1e-10 * (1 + std::abs(r))) r.imag(0);
    // Real coefficients: keep the upper half and mirror it, so pairs are exact conjugates.
    if (r.imag() < 0) r = std::conj(r);
    add_unique(roots, r);
  }
  std::vector<cd> all;
  for (const cd r : roots) {
    all.push_back(r);
    if (r.imag() > 0) all.push_back(std::conj(r));
  }
  return all;
}

double radius_bound(const SecondOrderSystem& sys,
                    const Delays& delays,
                    const Eigen::VectorXd& k,
                    double sigma) {
  // For Re s ≥ σ, |e^{−sτ}| ≤ e^{−στ}. D(s)v = 0 gives
  // |s|² λmin(M) ≤ |s| (‖C‖ + ‖B‖‖f‖e^{−στf}) + ‖K‖ + ‖B‖‖g‖e^{−στg}.
  const Eigen::Index n = sys.dofs();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sys.M, Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues()(0);
  const auto norm2 = [](const Eigen::MatrixXd& a) {
    return Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues()(0);
  };
  const double a =
      (norm2(sys.C) + sys.B.norm() * k.head(n).norm() * std::exp(-sigma * delays.tau_f)) / lmin;
  const double b =
      (norm2(sys.K) + sys.B.norm() * k.tail(n).norm() * std::exp(-sigma * delays.tau_g)) / lmin;
  return 0.5 * (a + std::sqrt(a * a + 4 * b));
}

}  // namespace

void SpectrumSettings::validate(std::string_view where) const {
  if (!std::isfinite(sigma))
    throw InvalidInput(fmt::format("{}: sigma = {} is not finite", where, sigma));
  if (collocation_nodes < 2 || (check_nodes != 0 && check_nodes < 2)) {
    throw InvalidInput(
        fmt::format("{}: collocation_nodes = {}, check_nodes = {}: expected ≥ 2 (0 "
                    "disables the check)",
                    where,
                    collocation_nodes,
                    check_nodes));
  }
  if (contour_samples_per_side < 16 || newton_max_iterations < 1 || !(newton_tolerance > 0)) {
    throw InvalidInput(
        fmt::format("{}: contour_samples_per_side = {} (expected ≥ 16), "
                    "newton_max_iterations = {} (≥ 1), newton_tolerance = {} (> 0)",
                    where,
                    contour_samples_per_side,
                    newton_max_iterations,
                    newton_tolerance));
  }
}

double Spectrum::abscissa() const {
  double a = -std::numeric_limits<double>::infinity();
  for (const auto& r : roots) a = std::max(a, r.s.real());
  return a;
}

cd characteristic_function(const SecondOrderSystem& system,
                           const Delays& delays,
                           const Eigen::VectorXd& k,
                           cd s) {
  return CharacteristicMatrix(system, delays, k).det(s);
}

std::optional<int> count_roots_in_rectangle(const SecondOrderSystem& system,
                                            const Delays& delays,
                                            const Eigen::VectorXd& k,
                                            double re_min,
                                            double re_max,
                                            double im,
                                            int samples_per_side) {
  const CharacteristicMatrix cm(system, delays, k);
  const std::array<cd, 5> corners{
      cd(re_min, -im), cd(re_max, -im), cd(re_max, im), cd(re_min, im), cd(re_min, -im)};
  double total = 0;
  for (int side = 0; side < 4; ++side) {
    const cd za = corners[static_cast<std::size_t>(side)],
             zb = corners[static_cast<std::size_t>(side) + 1];
    // Adaptive: a step whose phase moves more than 0.5 rad is bisected (to depth 40).
    struct Piece {
      double t0, t1;
      double a0, a1;
      int depth;
    };
    double t_prev = 0;
    double a_prev = std::arg(cm.det(za));
    for (int i = 1; i <= samples_per_side; ++i) {
      const double t = static_cast<double>(i) / samples_per_side;
      const cd d = cm.det(za + t * (zb - za));
      if (!(std::abs(d) > 0) || !std::isfinite(std::abs(d))) return std::nullopt;
      std::vector<Piece> stack{{t_prev, t, a_prev, std::arg(d), 0}};
      while (!stack.empty()) {
        const Piece p = stack.back();
        stack.pop_back();
        const double step = wrap(p.a1 - p.a0);
        if (std::abs(step) <= 0.5) {
          total += step;
          continue;
        }
        if (p.depth >= 40) return std::nullopt;  // det D vanishes (numerically) on the contour
        const double tm = 0.5 * (p.t0 + p.t1);
        const cd dm = cm.det(za + tm * (zb - za));
        if (!(std::abs(dm) > 0) || !std::isfinite(std::abs(dm))) return std::nullopt;
        const double am = std::arg(dm);
        // Process the left half first: push the right half below it.
        stack.push_back({tm, p.t1, am, p.a1, p.depth + 1});
        stack.push_back({p.t0, tm, p.a0, am, p.depth + 1});
      }
      t_prev = t;
      a_prev = std::arg(d);
    }
  }
  return static_cast<int>(std::lround(total / (2 * kPi)));
}

Spectrum delayed_spectrum(const SecondOrderSystem& system,
                          const Delays& delays,
                          const Eigen::VectorXd& k,
                          const SpectrumSettings& settings) {
  system.validate();
  delays.validate();
  settings.validate();
  const Eigen::Index n = system.dofs();
  if (k.size() != 2 * n) {
    throw InvalidInput(
        fmt::format("gain k has {} entries, expected 2N = {} ([f; g])", k.size(), 2 * n));
  }
  detail::check_finite("gain", "k", k);
  for (const int nodes : {settings.collocation_nodes, settings.check_nodes}) {
    if (generator_order(n, nodes) > kMaxGeneratorOrder) {
      throw InvalidInput(fmt::format(
          "spectrum: {} collocation nodes give a generator of order 2N(nodes + 1) = {:g}, above "
          "{} (at most {} nodes for N = {})",
          nodes,
          generator_order(n, nodes),
          kMaxGeneratorOrder,
          max_collocation_nodes(n),
          n));
    }
  }
  const CharacteristicMatrix cm(system, delays, k);
  Spectrum out;
  out.sigma = settings.sigma;
  out.collocation_nodes = settings.collocation_nodes;
  out.radius_bound = radius_bound(system, delays, k, settings.sigma);
  std::vector<cd> roots =
      refined_roots(cm,
                    generator_eigenvalues(system, delays, k, settings.collocation_nodes),
                    settings,
                    out.radius_bound);
  const auto merge_check = [&](int nodes) {
    const std::vector<cd> other = refined_roots(
        cm, generator_eigenvalues(system, delays, k, nodes), settings, out.radius_bound);
    double diff = 0;
    for (const cd r : other) {
      double best = std::numeric_limits<double>::infinity();
      for (const cd q : roots) best = std::min(best, std::abs(r - q));
      diff = std::max(diff, best);
    }
    for (const cd q : roots) {
      double best = std::numeric_limits<double>::infinity();
      for (const cd r : other) best = std::min(best, std::abs(r - q));
      diff = std::max(diff, best);
    }
    out.check_difference = diff;
    for (const cd r : other) add_unique(roots, r);
  };
  if (settings.check_nodes > 0 && delays.max() > 0) merge_check(settings.check_nodes);

  const double re_max = 1.01 * out.radius_bound + 1;
  const auto count = [&] {
    return count_roots_in_rectangle(system,
                                    delays,
                                    k,
                                    settings.sigma,
                                    std::max(re_max, settings.sigma + 1),
                                    re_max,
                                    settings.contour_samples_per_side);
  };
  if (settings.argument_principle) {
    out.argument_principle_count = count();
    if (!out.argument_principle_count) {
      out.note = fmt::format(
          "argument principle not reliable: det D vanishes (numerically) on "
          "the contour Re s = {}",
          settings.sigma);
    } else if (*out.argument_principle_count != static_cast<int>(roots.size()) &&
               delays.max() > 0) {
      // Never drop a root silently: retry with a finer discretisation before reporting.
      merge_check(2 * std::max(settings.collocation_nodes, settings.check_nodes));
    }
    if (out.argument_principle_count &&
        *out.argument_principle_count != static_cast<int>(roots.size())) {
      out.note = fmt::format("argument principle counts {} roots in Re s > {} but {} were found",
                             *out.argument_principle_count,
                             settings.sigma,
                             roots.size());
    }
  }
  std::sort(roots.begin(), roots.end(), [](cd a, cd b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() < b.imag();
  });
  const double detM = system.M.determinant();
  for (const cd s : roots) {
    out.roots.push_back(
        {s,
         std::abs(cm.det(s)) / (detM * std::pow(1 + std::abs(s), 2.0 * static_cast<double>(n)))});
  }
  return out;
}

}  // namespace delaylmi::analysis::receptance
