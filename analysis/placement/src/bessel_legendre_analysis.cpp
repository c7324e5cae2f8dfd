// The analysis LMI of docs/lmi-placement.md §2–§3.5, block by block as written there (the §
// below are that page's).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include <analysis/placement/bessel_legendre_analysis.hpp>
#include <analysis/receptance/invalid_input.hpp>
#include <lmi/expression.hpp>
#include <lmi/problem.hpp>

#include "layout.hpp"

namespace delaylmi::analysis::placement {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Expr;
using receptance::InvalidInput;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

namespace detail {

MatrixXd selector(Index n, Index block, Index dim) {
  MatrixXd S = MatrixXd::Zero(n, dim);
  S.block(0, block * n, n, n).setIdentity();
  return S;
}

Layout make_layout(const ScaledModel& model,
                   const VectorXd& k,
                   const LegendreOrders& orders,
                   double alpha) {
  // Distinct positive scaled delays, sorted (§3.1); equal delays give one segment.
  const std::vector<double> eta = delay::segment_ends({model.hf, model.hg});
  std::vector<int> segment_orders;
  for (std::size_t j = 0; j < eta.size(); ++j) {
    segment_orders.push_back(j == 0 ? orders.n1 : orders.n2);
  }
  Layout L;
  static_cast<delay::SegmentedLayout&>(L) =
      delay::segmented_layout(model.n(), eta, segment_orders, delay::FunctionalState::kMeans);
  // Velocity row Ā = (A0 + αT I) E_x + b r(k) with the exponential weights of §2.
  L.A = model.A0 + alpha * model.T * MatrixXd::Identity(L.n, L.n);
  L.slot_f = L.slot(model.hf);
  L.slot_g = L.slot(model.hg);
  L.weight_f = std::exp(alpha * model.tau_f);
  L.weight_g = std::exp(alpha * model.tau_g);
  // G = [Ā; F_{j,i}/δ_j] (F_{j,i} of §3.2).
  delay::with_dynamics(L, L.A * L.E[0] + model.b * velocity_row(model, L, k));
  return L;
}

void validate(const ScaledModel& model, const VectorXd& k, const AnalysisOptions& o) {
  if (model.n() == 0) throw InvalidInput("placement: empty ScaledModel (use ScaledModel::build)");
  if (k.size() != model.n()) {
    throw InvalidInput(fmt::format(
        "placement: gain k has {} entries, expected 2N = {} ([f; g])", k.size(), model.n()));
  }
  for (Index i = 0; i < k.size(); ++i) {
    if (!std::isfinite(k(i))) throw InvalidInput(fmt::format("placement: k({}) = {}", i, k(i)));
  }
  if (o.orders.n1 < 0 || o.orders.n2 < 0 || o.orders.n1 > 8 || o.orders.n2 > 8) {
    throw InvalidInput(
        fmt::format("placement: Legendre orders ({}, {}): expected 0..8 (2, 1 is "
                    "recommended)",
                    o.orders.n1,
                    o.orders.n2));
  }
  if (!std::isfinite(o.alpha)) throw InvalidInput("placement: alpha is not finite");
  if (!(o.trace_cap_factor > 0) || !std::isfinite(o.trace_cap_factor)) {
    throw InvalidInput(fmt::format(
        "placement: trace_cap_factor = {}: expected a finite value > 0 (1e3 works well)",
        o.trace_cap_factor));
  }
  if (!(o.certificate_rel_tol >= 0) || !std::isfinite(o.t_lower_bound)) {
    throw InvalidInput("placement: certificate_rel_tol must be ≥ 0 and t_lower_bound finite");
  }
}

MatrixXd psd_projection(const MatrixXd& X, double& clipped) {
  const MatrixXd Xs = 0.5 * (X + X.transpose());
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(Xs);
  clipped = std::min(clipped, es.eigenvalues().minCoeff());
  const VectorXd lam = es.eigenvalues().cwiseMax(0.0);
  return es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
}

MatrixXd velocity_row(const ScaledModel& model, const Layout& L, const VectorXd& k) {
  const auto f = static_cast<std::size_t>(L.slot_f);
  const auto g = static_cast<std::size_t>(L.slot_g);
  return L.weight_f * (k.transpose() * model.Wf * L.E[f]) +
         L.weight_g * (k.transpose() * model.Wg * L.E[g]);
}

MatrixXd finsler_pad(const Layout& L) {
  MatrixXd pad = MatrixXd::Zero(L.dim, L.dim + L.n);
  pad.rightCols(L.dim).setIdentity();
  return pad;
}

Layout finsler_layout(const Layout& L) {
  if (L.finsler) return L;
  const MatrixXd pad = finsler_pad(L);
  Layout d = L;
  d.finsler = true;
  d.dim = L.dim + L.n;
  for (auto& E : d.E) E = E * pad;
  for (auto& row : d.W) {
    for (auto& W : row) W = W * pad;
  }
  for (auto& row : d.F) {
    for (auto& F : row) F = F * pad;
  }
  const MatrixXd Exdot = selector(L.n, 0, d.dim);
  d.Abar = Exdot;
  d.H = L.H * pad;
  d.G = L.G * pad;
  d.G.topRows(L.n) = Exdot;
  return d;
}

MatrixXd finsler_constraint(const Layout& L) {
  return L.Abar * finsler_pad(L) - selector(L.n, 0, L.dim + L.n);
}

Certificate certify_matrices(MatrixXd phi, MatrixXd ppos, double clipped, double rel_tol) {
  Certificate c;
  c.clipped = clipped;
  phi = 0.5 * (phi + phi.transpose());
  ppos = 0.5 * (ppos + ppos.transpose());
  if (!phi.allFinite() || !ppos.allFinite()) return c;
  c.max_eig_phi =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(phi, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  c.min_eig_ppos = Eigen::SelfAdjointEigenSolver<MatrixXd>(ppos, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .minCoeff();
  c.scale = std::max(phi.cwiseAbs().maxCoeff(), ppos.cwiseAbs().maxCoeff());
  c.certified = c.max_eig_phi < -rel_tol * c.scale && c.min_eig_ppos > rel_tol * c.scale;
  return c;
}

// §3.5: rebuild Φ and Ppos from P and the PSD projections of S_j, R_j.
Certificate certify(const Layout& L,
                    const MatrixXd& P,
                    const std::vector<MatrixXd>& S,
                    const std::vector<MatrixXd>& R,
                    double rel_tol,
                    const MatrixXd* slack) {
  double clipped = 0;
  const MatrixXd Ps = 0.5 * (P + P.transpose());
  std::vector<MatrixXd> Sp, Rp;
  for (const MatrixXd& X : S) Sp.push_back(psd_projection(X, clipped));
  for (const MatrixXd& X : R) Rp.push_back(psd_projection(X, clipped));
  MatrixXd phi = assemble_phi(L, Ps, Sp, Rp);
  if (slack != nullptr) phi += *slack;
  return certify_matrices(std::move(phi), assemble_ppos(L, Ps, Sp), clipped, rel_tol);
}


MarginVariables add_margin_variables(lmi::Problem& p, const Layout& L) {
  MarginVariables v;
  v.P = p.symmetric(L.pdim, "P");
  for (Index j = 0; j < L.m; ++j) {
    v.S.push_back(p.symmetric(L.n, fmt::format("S{}", j + 1)));
    v.R.push_back(p.symmetric(L.n, fmt::format("R{}", j + 1)));
  }
  v.t = p.scalar("t");
  return v;
}

MarginConstraints add_margin_constraints(lmi::Problem& p,
                                         const Layout& L,
                                         const MarginVariables& v,
                                         const Expr* slack,
                                         const AnalysisOptions& o) {
  MarginConstraints c;
  std::vector<Expr> S, R;
  for (const auto& x : v.S) S.emplace_back(x);
  for (const auto& x : v.R) R.emplace_back(x);
  const Expr P = v.P;
  Expr phi = assemble_phi(L, P, S, R);
  if (slack != nullptr) phi += *slack;
  const Expr ppos = assemble_ppos(L, P, S);
  const auto pdim = static_cast<double>(L.pdim);
  c.phi = p.constraints().size();
  c.ppos = c.phi + 1;
  p.add("phi", lmi::times_identity(v.t, L.dim) - phi >= 0.0);     // t I − Φ ⪰ 0
  p.add("ppos", ppos + lmi::times_identity(v.t, L.pdim) >= 0.0);  // Ppos + t I ⪰ 0
  p.add("trace_ppos", lmi::trace(ppos) == pdim);                  // tr(Ppos) = dim(Ppos)
  const double cap = o.trace_cap_factor * pdim;
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    c.psd.push_back(p.constraints().size());
    p.add(fmt::format("S{}_psd", j + 1), S[ju] >= 0.0);
    c.psd.push_back(p.constraints().size());
    p.add(fmt::format("R{}_psd", j + 1), R[ju] >= 0.0);
  }
  for (Index j = 0; j < L.m; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    p.add(fmt::format("S{}_trace_cap", j + 1), lmi::trace(S[ju]) <= cap);
    p.add(fmt::format("R{}_trace_cap", j + 1), lmi::trace(R[ju]) <= cap);
  }
  p.add("t_lower", Expr(v.t) >= o.t_lower_bound);
  p.minimize(v.t);
  return c;
}

AnalysisReport margin_report(const lmi::Result& r,
                             const Layout& L,
                             const MarginVariables& v,
                             const AnalysisOptions& o) {
  AnalysisReport rep;
  rep.alpha = o.alpha;
  rep.orders = o.orders;
  rep.segments = L.m;
  rep.xi_dim = L.dim;
  rep.ppos_dim = L.pdim;
  rep.status = r.status;
  rep.message = r.message;
  rep.size = r.size;
  if (!r.y) return rep;
  rep.margin = -r.value(v.t)(0, 0);
  rep.P = r.value(v.P);
  for (const auto& x : v.S) rep.S.push_back(r.value(x));
  for (const auto& x : v.R) rep.R.push_back(r.value(x));
  return rep;
}

}  // namespace detail

namespace {

using detail::assemble_phi;
using detail::assemble_ppos;
using detail::certify;
using detail::Layout;
using detail::make_layout;
using detail::validate;

struct Built {
  lmi::Problem p;
  Layout L;
  detail::MarginVariables v;
  detail::MarginConstraints c;
};

Built build(const ScaledModel& model, const VectorXd& k, const AnalysisOptions& o) {
  validate(model, k, o);
  Built b{lmi::Problem{}, make_layout(model, k, o.orders, o.alpha), {}, {}};
  b.v = detail::add_margin_variables(b.p, b.L);
  b.c = detail::add_margin_constraints(b.p, b.L, b.v, nullptr, o);
  return b;
}

}  // namespace

const char* to_string(Evidence e) { return e == Evidence::kProved ? "proved" : "numeric"; }

ScaledModel ScaledModel::build(const receptance::SecondOrderSystem& plant,
                               const receptance::Delays& delays,
                               double time_scale) {
  plant.validate("placement plant");
  delays.validate("placement delays");
  if (!std::isfinite(time_scale)) throw InvalidInput("placement: time_scale is not finite");
  const Index N = plant.dofs();
  ScaledModel s;
  s.tau_f = delays.tau_f;
  s.tau_g = delays.tau_g;
  s.T = time_scale > 0 ? time_scale : (delays.max() > 0 ? delays.max() : 1.0);
  // K Φ = M Φ diag(ω²), ΦᵀMΦ = I (generalised symmetric-definite eigenproblem).
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> ges(plant.K, plant.M);
  if (ges.info() != Eigen::Success) throw InvalidInput("placement: eig(K, M) failed");
  s.modes = ges.eigenvectors();
  const VectorXd w2 = ges.eigenvalues();
  s.omega = w2.cwiseMax(0.0).cwiseSqrt();
  const MatrixXd I = MatrixXd::Identity(N, N);
  const double T = s.T;
  s.A0 = MatrixXd::Zero(2 * N, 2 * N);
  s.A0.topRightCorner(N, N) = I;
  s.A0.bottomLeftCorner(N, N) = -(T * T) * MatrixXd(w2.asDiagonal());
  s.A0.bottomRightCorner(N, N) = -T * (s.modes.transpose() * plant.C * s.modes);
  s.b = VectorXd::Zero(2 * N);
  s.b.tail(N) = (T * T) * (s.modes.transpose() * plant.B);
  s.Wf = MatrixXd::Zero(2 * N, 2 * N);
  s.Wf.topRightCorner(N, N) = s.modes / T;
  s.Wg = MatrixXd::Zero(2 * N, 2 * N);
  s.Wg.bottomLeftCorner(N, N) = s.modes;
  s.hf = delays.tau_f / T;
  s.hg = delays.tau_g / T;
  return s;
}

lmi::Problem analysis_problem(const ScaledModel& model,
                              const VectorXd& k,
                              const AnalysisOptions& options) {
  return build(model, k, options).p;
}

AnalysisReport analyse(const ScaledModel& model,
                       const VectorXd& k,
                       const AnalysisOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Built b = build(model, k, options);
  const lmi::Result r = lmi::solve(b.p, options.solve);
  AnalysisReport rep = detail::margin_report(r, b.L, b.v, options);
  if (rep.margin && rep.P.allFinite()) {
    rep.certificate = certify(b.L, rep.P, rep.S, rep.R, options.certificate_rel_tol);
  }
  // §3.5, proved: only where the floating-point certificate passes (so that a proved
  // certificate is also a numerically verified one).
  if (rep.certified()) {
    rep.proof = detail::prove(b.p, b.c, *r.y, b.v.t, options.proof);
  } else {
    rep.proof.reason = "not attempted: the floating-point certificate fails";
  }
  rep.seconds = seconds_since(t0);
  return rep;
}

Proof prove_certificate(const ScaledModel& model,
                        const VectorXd& k,
                        const AnalysisOptions& options,
                        const VectorXd& y) {
  const Built b = build(model, k, options);
  if (!y.allFinite()) {
    Proof p;
    p.reason = "the point is not finite";
    return p;
  }
  return detail::prove(b.p, b.c, y, b.v.t, options.proof);
}

DecayRateReport max_certified_decay_rate(const ScaledModel& model,
                                         const VectorXd& k,
                                         const AnalysisOptions& options,
                                         const DecayRateOptions& search) {
  if (!(search.tolerance > 0) || !(search.max_alpha > 0) || !(search.min_alpha < 0)) {
    throw InvalidInput(
        "placement: decay-rate search needs tolerance > 0, max_alpha > 0 and "
        "min_alpha < 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  DecayRateReport out;
  AnalysisOptions o = options;
  out.decided_on = search.decide_on;
  const auto raise = [](std::optional<double>& best, double alpha) {
    if (!best || alpha > *best) best = alpha;
  };
  auto test = [&](double alpha) {
    o.alpha = alpha;
    AnalysisReport r = analyse(model, k, o);
    ++out.sdps;
    if (r.proved()) raise(out.alpha_proved, alpha);
    if (r.certified()) raise(out.alpha_numeric, alpha);
    if (r.accepted(search.decide_on)) {
      out.alpha = alpha;
      out.at_alpha = std::move(r);
      return true;
    }
    out.upper = alpha;
    return false;
  };
  double lo = 0;
  double hi = 0;
  if (test(0.0)) {
    lo = 0;
    for (double a = 1;; a *= 2) {
      if (a > search.max_alpha) {
        out.seconds = seconds_since(t0);
        return out;  // certified up to max_alpha; upper stays unset
      }
      if (!test(a)) {
        hi = a;
        break;
      }
      lo = a;
    }
  } else {
    hi = 0;
    for (double a = -1;; a *= 2) {
      if (a < search.min_alpha) {
        out.seconds = seconds_since(t0);
        return out;
      }
      if (test(a)) {
        lo = a;
        break;
      }
      hi = a;
    }
  }
  while (hi - lo > search.tolerance) {
    const double mid = 0.5 * (lo + hi);
    if (test(mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  out.upper = hi;
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace delaylmi::analysis::placement
