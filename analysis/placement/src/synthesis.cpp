// The synthesis of docs/lmi-placement.md §4: Finsler form, rank-one split, alternating
// convex steps with decay-rate continuation and extrapolation, every accepted iterate verified.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <analysis/placement/synthesis.hpp>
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

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// |Y_ij| ≤ box for every entry of Y (dim_d × n), as pairs of scalar inequalities.
void add_box(lmi::Problem& p, const Expr& Y, double box) {
  for (Index i = 0; i < Y.rows(); ++i) {
    for (Index j = 0; j < Y.cols(); ++j) {
      const Expr e = Y(i, j);
      p.add(fmt::format("Y_box_upper({},{})", i + 1, j + 1), e <= box);
      p.add(fmt::format("Y_box_lower({},{})", i + 1, j + 1), e >= -box);
    }
  }
}

// b⁺ = bᵀ/(bᵀb) and Π = I − b bᵀ/(bᵀb) = Nᵀ N, N ((n−1) × n) an orthonormal basis of b⊥.
// Step B parametrises ZΠ as Z̃ N with Z̃ = Z Nᵀ (dim_d × (n−1)): the same set of Y, without the
// dim_d directions of Z along b that never enter the LMI (they make the SDP's constraints
// linearly dependent).
struct Split {
  MatrixXd b_plus;  // 1 × n
  MatrixXd Pi;      // n × n
  MatrixXd N;       // (n − 1) × n
};

Split rank_one_split(const VectorXd& b) {
  const double bb = b.squaredNorm();
  if (!(bb > 0)) throw InvalidInput("placement synthesis: the input vector b of the model is zero");
  Split s;
  s.b_plus = b.transpose() / bb;
  s.Pi = MatrixXd::Identity(b.size(), b.size()) - b * b.transpose() / bb;
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(s.Pi);  // eigenvalues 0, 1, …, 1 (ascending)
  s.N = es.eigenvectors().rightCols(b.size() - 1).transpose();
  return s;
}

// Step B (§4.1, §4.2): the Finsler SDP at α with y = Y b fixed, over (P, S, R, Z, kr, t).
struct StepB {
  AnalysisReport analysis;  // margin t_B = −μ, certificate of the Finsler matrix at kr′
  VectorXd kr;              // kr′ (empty if the solver returned no point)
  int ms_rows = 0;
};

struct MsData {
  const MsConstraint* ms = nullptr;
  Eigen::MatrixXcd aV;   // a_i V (nω × r)
  Eigen::VectorXcd z0;   // 1 − a_i k0
};

Eigen::VectorXcd distances(const MsData& d, const VectorXd& kr) {
  return d.z0 - d.aV * kr.cast<std::complex<double>>();
}

// Step B' of the Ms phase: maximise the smallest linearised distance ρ in a trust region,
// with the Finsler margin t ≤ t_max.
struct MsPhaseStep {
  double t_max = 0;
  double trust = 0;
};

StepB step_b(const ScaledModel& model,
             const VectorXd& k0,
             const MatrixXd& V,
             const VectorXd& kr_current,
             const VectorXd& y,
             const AnalysisOptions& o,
             double y_box,
             const MsData& msd,
             const MsPhaseStep* phase = nullptr) {
  const detail::Layout L0 = detail::make_layout(model, k0, o.orders, o.alpha);
  const detail::Layout Ld = detail::finsler_layout(L0);
  const MatrixXd Ad0 = detail::finsler_constraint(L0);
  const MatrixXd pad = detail::finsler_pad(L0);
  const Split sp = rank_one_split(model.b);
  lmi::Problem p;
  const detail::MarginVariables v = detail::add_margin_variables(p, Ld);
  const lmi::Variable Z = p.full(Ld.dim, L0.n - 1, "Z");
  const lmi::Variable kr = p.full(V.cols(), 1, "kr");
  const Expr Ze = Z;
  const Expr kre = kr;
  // Y Ad(kr) = y b⁺ Ad0 + Z̃ N Ad0 + Σ_l kr_l y r_l  (N b = 0, b⁺ b = 1).
  const MatrixXd yb = y * sp.b_plus;
  Expr YAd = Expr(MatrixXd(yb * Ad0)) + Ze * MatrixXd(sp.N * Ad0);
  for (Index l = 0; l < V.cols(); ++l) {
    const MatrixXd rl = detail::velocity_row(model, L0, V.col(l)) * pad;  // 1 × dim_d
    YAd += kre(l, 0).times_scalar_expr(MatrixXd(y * rl));
  }
  const Expr slack = lmi::He(YAd);
  detail::add_margin_constraints(p, Ld, v, &slack, o);
  add_box(p, Expr(yb) + Ze * sp.N, y_box);
  StepB out;
  std::optional<lmi::Variable> rho_var;
  if (phase != nullptr) {
    rho_var = p.scalar("rho");
    p.add("t_certified", v.t <= phase->t_max);
    for (Index l = 0; l < V.cols(); ++l) {
      p.add(fmt::format("trust_upper({})", l + 1), kre(l, 0) <= kr_current(l) + phase->trust);
      p.add(fmt::format("trust_lower({})", l + 1), kre(l, 0) >= kr_current(l) - phase->trust);
    }
    p.maximize(*rho_var);
  }
  if (msd.ms != nullptr) {
    const Eigen::VectorXcd zc = distances(msd, kr_current);
    const double rho_target = 1.0 / msd.ms->target;
    const VectorXd dist = zc.cwiseAbs();
    const Index nw = dist.size();
    std::vector<char> active(static_cast<std::size_t>(nw), 0);
    for (Index i = 0; i < nw; ++i) {
      const bool minimum =
          (i == 0 || dist(i) <= dist(i - 1)) && (i + 1 == nw || dist(i) <= dist(i + 1));
      if (!minimum || !(dist(i) <= msd.ms->activation)) continue;
      for (Index j = std::max<Index>(0, i - msd.ms->neighbours);
           j <= std::min<Index>(nw - 1, i + msd.ms->neighbours);
           ++j) {
        active[static_cast<std::size_t>(j)] = 1;
      }
    }
    for (Index i = 0; i < nw; ++i) {
      const double r = dist(i);
      if (active[static_cast<std::size_t>(i)] == 0 || !(r > 0)) continue;
      ++out.ms_rows;
      // Re(z̄_c z(kr))/|z_c| = Re(z̄_c z0)/|z_c| − Re(z̄_c aV)/|z_c| · kr ≥ ρ_i.
      const std::complex<double> w = std::conj(zc(i)) / r;
      const double c0 = (w * msd.z0(i)).real();
      const MatrixXd row = (w * msd.aV.row(i)).real();
      if (rho_var) {
        p.add(fmt::format("Ms_grid({})", i + 1), c0 - row * kre - Expr(*rho_var) >= 0.0);
        continue;
      }
      // Strictly inside at the current kr (an interior point for the solver).
      const double rho = std::min(rho_target, r * (1 - 1e-3));
      p.add(fmt::format("Ms_grid({})", i + 1), c0 - row * kre >= rho);
    }
  }
  const lmi::Result r = lmi::solve(p, o.solve);
  out.analysis = detail::margin_report(r, Ld, v, o);
  if (!r.y || !out.analysis.P.allFinite()) return out;
  out.kr = r.value(kr);
  if (!out.kr.allFinite()) {
    out.kr.resize(0);
    return out;
  }
  // Certificate of the Finsler matrix at kr′, rebuilt from Ad(k′) computed afresh.
  const VectorXd k = k0 + V * out.kr;
  const detail::Layout Lk = detail::make_layout(model, k, o.orders, o.alpha);
  const MatrixXd Y = yb + r.value(Z) * sp.N;
  const MatrixXd YAdk = Y * detail::finsler_constraint(Lk);
  const MatrixXd he = YAdk + YAdk.transpose();
  out.analysis.certificate = detail::certify(Ld,
                                             out.analysis.P,
                                             out.analysis.S,
                                             out.analysis.R,
                                             o.certificate_rel_tol,
                                             &he);
  return out;
}

void validate_synthesis(const ScaledModel& model,
                        const VectorXd& k0,
                        const MatrixXd& V,
                        const SynthesisOptions& o) {
  detail::validate(model, k0, o.analysis);
  if (V.rows() != model.n() || V.cols() == 0) {
    throw InvalidInput(fmt::format(
        "placement synthesis: V is {}×{}, expected 2N = {} rows and at least one column",
        V.rows(),
        V.cols(),
        model.n()));
  }
  if (!V.allFinite()) throw InvalidInput("placement synthesis: V has a NaN or Inf entry");
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!positive(o.tol_alpha) || !positive(o.d0) || !positive(o.d_max) || !(o.grow >= 1) ||
      !std::isfinite(o.grow) || !positive(o.y_box) || !(o.back_off >= 0) || o.n_stall < 1 ||
      o.max_iterations < 0 || !positive(o.wall_seconds)) {
    throw InvalidInput(
        "placement synthesis: settings need tol_alpha, d0, d_max, y_box, wall_seconds > 0, "
        "grow ≥ 1, back_off ≥ 0, n_stall ≥ 1, max_iterations ≥ 0");
  }
  for (const double beta : o.extrapolation) {
    if (!positive(beta)) {
      throw InvalidInput(
          fmt::format("placement synthesis: extrapolation factor {} must be > 0", beta));
    }
  }
  if (o.ms) {
    if (!(o.ms->target > 1) || !std::isfinite(o.ms->target)) {
      throw InvalidInput(
          fmt::format("placement synthesis: Ms target {} must be > 1", o.ms->target));
    }
    if (o.ms->rows.cols() != model.n() || o.ms->rows.rows() == 0 || !o.ms->rows.allFinite()) {
      throw InvalidInput(fmt::format(
          "placement synthesis: Ms rows are {}×{}, expected nω × 2N = {} columns, finite",
          o.ms->rows.rows(),
          o.ms->rows.cols(),
          model.n()));
    }
    if (!(o.ms->activation >= 1.0 / o.ms->target)) {
      throw InvalidInput("placement synthesis: Ms activation radius must be ≥ 1/target");
    }
    if (o.ms->phase_iterations < 0 || !(o.ms->phase_alpha_drop >= 0) ||
        !std::isfinite(o.ms->phase_alpha_drop) || !(o.ms->phase_trust > 0) ||
        !std::isfinite(o.ms->phase_trust)) {
      throw InvalidInput(fmt::format(
          "placement synthesis: Ms phase settings (iterations {}, alpha drop {}, trust {}): "
          "expected iterations ≥ 0, a finite drop ≥ 0 and a finite trust > 0",
          o.ms->phase_iterations, o.ms->phase_alpha_drop, o.ms->phase_trust));
    }
  }
  if (o.alpha_goal && !std::isfinite(*o.alpha_goal)) {
    throw InvalidInput("placement synthesis: alpha_goal is not finite");
  }
}

}  // namespace

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kStall:
      return "stall";
    case StopReason::kAlphaGoal:
      return "alpha_goal";
    case StopReason::kMaxIterations:
      return "max_iterations";
    case StopReason::kWallClock:
      return "wall_clock";
    case StopReason::kNoStartCertificate:
      return "no_start_certificate";
    case StopReason::kFinslerFailure:
      return "finsler_failure";
  }
  return "max_iterations";
}

const char* to_string(MsPhaseStop s) {
  switch (s) {
    case MsPhaseStop::kTargetMet:
      return "target_met";
    case MsPhaseStop::kTrustRegion:
      return "trust_region";
    case MsPhaseStop::kIterations:
      return "iterations";
    case MsPhaseStop::kWallClock:
      return "wall_clock";
    case MsPhaseStop::kFinslerFailure:
      return "finsler_failure";
    case MsPhaseStop::kNotCertified:
      return "not_certified";
  }
  return "iterations";
}

FinslerReport finsler_analyse(const ScaledModel& model,
                              const VectorXd& k,
                              const AnalysisOptions& o,
                              double y_box) {
  const auto t0 = Clock::now();
  detail::validate(model, k, o);
  if (!(y_box > 0) || !std::isfinite(y_box)) {
    throw InvalidInput("placement: y_box must be finite and > 0");
  }
  const detail::Layout L = detail::make_layout(model, k, o.orders, o.alpha);
  const detail::Layout Ld = detail::finsler_layout(L);
  const MatrixXd Ad = detail::finsler_constraint(L);
  lmi::Problem p;
  const detail::MarginVariables v = detail::add_margin_variables(p, Ld);
  const lmi::Variable Y = p.full(Ld.dim, L.n, "Y");
  const Expr Ye = Y;
  const Expr slack = lmi::He(Ye * Ad);
  detail::add_margin_constraints(p, Ld, v, &slack, o);
  add_box(p, Ye, y_box);
  FinslerReport out;
  const lmi::Result r = lmi::solve(p, o.solve);
  out.analysis = detail::margin_report(r, Ld, v, o);
  if (r.y && out.analysis.P.allFinite()) {
    out.Y = r.value(Y);
    const MatrixXd YAd = out.Y * Ad;
    const MatrixXd he = YAd + YAd.transpose();
    out.analysis.certificate = detail::certify(
        Ld, out.analysis.P, out.analysis.S, out.analysis.R, o.certificate_rel_tol, &he);
  }
  out.analysis.seconds = seconds_since(t0);
  return out;
}

SynthesisReport synthesise(const ScaledModel& model,
                           const VectorXd& k0,
                           const MatrixXd& V,
                           const SynthesisOptions& o) {
  validate_synthesis(model, k0, V, o);
  const auto t0 = Clock::now();
  SynthesisReport rep;
  const auto out_of_time = [&] { return seconds_since(t0) > o.wall_seconds; };
  const auto gain = [&](const VectorXd& kr) -> VectorXd { return k0 + V * kr; };
  AnalysisOptions ao = o.analysis;

  MsData msd;
  if (o.ms) {
    msd.ms = &*o.ms;
    msd.aV = o.ms->rows * V.cast<std::complex<double>>();
    msd.z0 = Eigen::VectorXcd::Ones(o.ms->rows.rows()) - o.ms->rows * k0.cast<std::complex<double>>();
  }
  const auto min_distance = [&](const VectorXd& kr) {
    return distances(msd, kr).cwiseAbs().minCoeff();
  };

  // Step 1 of §4.2: orders (§4.3), then α := α*(k0) − back_off.
  const auto alpha_star = [&](const LegendreOrders& orders) {
    AnalysisOptions a = ao;
    a.orders = orders;
    const DecayRateReport d = max_certified_decay_rate(model, k0, a, o.decay);
    rep.sdps += d.sdps;
    return d;
  };
  std::optional<double> start;
  if (o.orders) {
    rep.orders = *o.orders;
    rep.orders_rule = "given";
    start = alpha_star(rep.orders).alpha;
  } else {
    const DecayRateReport d11 = alpha_star({1, 1});
    const DecayRateReport d21 = alpha_star({2, 1});
    if (d11.alpha && d21.alpha &&
        std::abs(*d21.alpha - *d11.alpha) <= std::max(0.05, 0.05 * std::abs(*d21.alpha))) {
      rep.orders = {1, 1};
      start = d11.alpha;
      rep.orders_rule = fmt::format(
          "(1,1): alpha*(k0) = {:.4g} within max(0.05, 5%) of (2,1)'s {:.4g}", *d11.alpha, *d21.alpha);
    } else {
      rep.orders = {2, 1};
      start = d21.alpha;
      rep.orders_rule =
          d11.alpha && d21.alpha
              ? fmt::format("(2,1): alpha*(k0) = {:.4g} with (1,1) vs {:.4g} with (2,1)",
                            *d11.alpha,
                            *d21.alpha)
              : std::string("(2,1): no alpha*(k0) certificate with (1,1)");
    }
  }
  ao.orders = rep.orders;
  rep.start_alpha = start;
  VectorXd kr = VectorXd::Zero(V.cols());
  rep.kr = kr;
  rep.k = gain(kr);
  if (!start) {
    rep.stop_reason = StopReason::kNoStartCertificate;
    rep.seconds = seconds_since(t0);
    return rep;
  }
  double alpha = *start - o.back_off;
  double d = o.d0;
  int stall = 0;

  // A direct-form certificate of (kr, α), with the Ms acceptance rule when set.
  const auto direct_ok = [&](const VectorXd& kr_try, double a, const VectorXd& kr_ref) {
    if (msd.ms != nullptr) {
      const double need = std::min(1.0 / msd.ms->target, min_distance(kr_ref)) - 1e-6;
      if (!(min_distance(kr_try) >= need)) return false;
    }
    AnalysisOptions x = ao;
    x.alpha = a;
    ++rep.sdps;
    return analyse(model, gain(kr_try), x).certified();
  };

  // Step A: the Finsler analysis at (kr, x.alpha); y = Y b when its margin t_A < 0 (h.t_a).
  const auto step_a = [&](const VectorXd& kr_at, const AnalysisOptions& x,
                          SynthesisIteration& h) -> std::optional<VectorXd> {
    const FinslerReport fa = finsler_analyse(model, gain(kr_at), x, o.y_box);
    ++rep.sdps;
    if (fa.analysis.margin) h.t_a = -*fa.analysis.margin;
    if (!fa.analysis.margin || fa.Y.size() == 0 || !(*h.t_a < 0)) return std::nullopt;
    return VectorXd(fa.Y * model.b);
  };

  // A certificate at the start point (α*(k0) was certified; α − back_off is then too, but
  // verify: monotonicity in α is not a theorem of the LMI).
  if (!direct_ok(kr, alpha, kr)) {
    alpha = *start;
  }
  rep.stop_reason = StopReason::kMaxIterations;
  for (int it = 1; it <= o.max_iterations; ++it) {
    if (o.alpha_goal && alpha >= *o.alpha_goal) {
      rep.stop_reason = StopReason::kAlphaGoal;
      break;
    }
    if (out_of_time()) {
      rep.stop_reason = StopReason::kWallClock;
      break;
    }
    SynthesisIteration h;
    h.iteration = it;
    // A: Finsler analysis at (kr, α) → y = Y b.
    AnalysisOptions x = ao;
    x.alpha = alpha;
    const std::optional<VectorXd> ya = step_a(kr, x, h);
    if (!ya) {
      rep.stop_reason = StopReason::kFinslerFailure;
      break;
    }
    const VectorXd& y = *ya;
    if (out_of_time()) {
      rep.stop_reason = StopReason::kWallClock;
      break;
    }
    // B: y fixed, kr free.
    const StepB sb = step_b(model, k0, V, kr, y, x, o.y_box, msd);
    ++rep.sdps;
    if (sb.analysis.margin) h.t_b = -*sb.analysis.margin;
    h.b_status = lmi::to_string(sb.analysis.status);
    h.ms_rows = sb.ms_rows;
    VectorXd kr_new = kr;
    if (sb.kr.size() == V.cols()) {
      bool ok = sb.analysis.certified();
      if (ok && msd.ms != nullptr) {
        ok = min_distance(sb.kr) >= std::min(1.0 / msd.ms->target, min_distance(kr)) - 1e-6;
      }
      if (!ok) ok = direct_ok(sb.kr, alpha, kr);
      if (ok) {
        h.b_certified = true;
        kr_new = sb.kr;
      }
    }
    bool raised = false;
    // C: extrapolate along the step, at α + d.
    if ((kr_new - kr).norm() > 1e-12 * (1 + kr.norm())) {
      for (const double beta : o.extrapolation) {
        if (out_of_time()) break;
        const VectorXd kr_try = kr + beta * (kr_new - kr);
        if (direct_ok(kr_try, alpha + d, kr_new)) {
          kr_new = kr_try;
          alpha += d;
          d = std::min(o.grow * d, o.d_max);
          h.beta = beta;
          raised = true;
          break;
        }
      }
    }
    kr = kr_new;
    // D: raise α while certified.
    while (!out_of_time() && !(o.alpha_goal && alpha >= *o.alpha_goal) &&
           direct_ok(kr, alpha + d, kr)) {
      alpha += d;
      d = std::min(o.grow * d, o.d_max);
      ++h.raises;
      raised = true;
    }
    if (raised) {
      stall = 0;
    } else {
      d = std::max(0.5 * d, o.tol_alpha);
      ++stall;
    }
    h.alpha = alpha;
    h.step = d;
    h.kr = kr;
    if (msd.ms != nullptr) h.min_distance = min_distance(kr);
    h.seconds = seconds_since(t0);
    rep.history.push_back(h);
    rep.iterations = it;
    if (stall >= o.n_stall) {
      rep.stop_reason = StopReason::kStall;
      break;
    }
  }
  if (rep.stop_reason == StopReason::kMaxIterations && o.alpha_goal && alpha >= *o.alpha_goal) {
    rep.stop_reason = StopReason::kAlphaGoal;
  }

  // Ms phase (see MsConstraint): at a lowered α_fix, raise the distance to −1 directly.
  if (msd.ms != nullptr && msd.ms->phase_iterations > 0 && rep.iterations > 0 &&
      min_distance(kr) < 1.0 / msd.ms->target) {
    const double alpha_before = alpha;
    const double a_fix = alpha - msd.ms->phase_alpha_drop * std::max(1.0, std::abs(alpha));
    rep.ms_phase_alpha = a_fix;
    const auto certified_at = [&](const VectorXd& kr_try, double a) {
      AnalysisOptions x = ao;
      x.alpha = a;
      ++rep.sdps;
      return analyse(model, gain(kr_try), x).certified();
    };
    double trust = msd.ms->phase_trust;
    rep.ms_phase_stop = MsPhaseStop::kIterations;
    if (!certified_at(kr, a_fix)) {
      rep.ms_phase_stop = MsPhaseStop::kNotCertified;
    } else {
      alpha = a_fix;
      for (int j = 1; j <= msd.ms->phase_iterations; ++j) {
        if (min_distance(kr) >= 1.0 / msd.ms->target) {
          rep.ms_phase_stop = MsPhaseStop::kTargetMet;
          break;
        }
        if (trust < 1e-4) {
          rep.ms_phase_stop = MsPhaseStop::kTrustRegion;
          break;
        }
        if (out_of_time()) {
          rep.ms_phase_stop = MsPhaseStop::kWallClock;
          break;
        }
        SynthesisIteration h;
        h.iteration = rep.iterations + 1;
        h.ms_phase = true;
        AnalysisOptions x = ao;
        x.alpha = a_fix;
        const std::optional<VectorXd> ya = step_a(kr, x, h);
        if (!ya) {
          rep.ms_phase_stop = MsPhaseStop::kFinslerFailure;
          break;
        }
        const MsPhaseStep ps{.t_max = 0.5 * *h.t_a, .trust = trust};
        const StepB sb = step_b(model, k0, V, kr, *ya, x, o.y_box, msd, &ps);
        ++rep.sdps;
        if (sb.analysis.margin) h.t_b = -*sb.analysis.margin;
        h.b_status = lmi::to_string(sb.analysis.status);
        h.ms_rows = sb.ms_rows;
        bool ok = sb.kr.size() == V.cols() && min_distance(sb.kr) > min_distance(kr) + 1e-9;
        if (ok) ok = sb.analysis.certified() || certified_at(sb.kr, a_fix);
        if (ok) {
          h.b_certified = true;
          kr = sb.kr;
          trust = std::min(1.5 * trust, 4 * msd.ms->phase_trust);
        } else {
          trust *= 0.5;
        }
        h.alpha = alpha;
        h.step = d;
        h.trust = trust;
        h.kr = kr;
        h.min_distance = min_distance(kr);
        h.seconds = seconds_since(t0);
        rep.history.push_back(h);
        rep.iterations = h.iteration;
      }
      if (rep.ms_phase_stop == MsPhaseStop::kIterations && min_distance(kr) >= 1.0 / msd.ms->target) {
        rep.ms_phase_stop = MsPhaseStop::kTargetMet;
      }
      // Raise α again while certified (the acceptance rule keeps the distance reached):
      // steps from half the drop, halved on failure down to tol_alpha.
      for (double dr = 0.5 * (alpha_before - a_fix); dr >= o.tol_alpha && !out_of_time();) {
        if (direct_ok(kr, alpha + dr, kr)) {
          alpha += dr;
        } else {
          dr *= 0.5;
        }
      }
    }
  }

  // Step 4 of §4.2: the final direct-form certificate, verified (§3.5).
  rep.kr = kr;
  rep.k = gain(kr);
  rep.alpha = alpha;
  AnalysisOptions fin = ao;
  fin.alpha = alpha;
  rep.final_analysis = analyse(model, rep.k, fin);
  ++rep.sdps;
  rep.certified = rep.final_analysis.certified();
  if (o.sharpen_orders) {
    AnalysisOptions a = ao;
    a.orders = *o.sharpen_orders;
    const DecayRateReport dr = max_certified_decay_rate(model, rep.k, a, o.decay);
    rep.sdps += dr.sdps;
    rep.sharpened_alpha = dr.alpha;
    rep.sharpen_orders = o.sharpen_orders;
  }
  rep.seconds = seconds_since(t0);
  return rep;
}

}  // namespace delaylmi::analysis::placement
