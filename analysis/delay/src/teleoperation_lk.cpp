// The LMIs of docs/teleoperation.md §2-§3, written block by block as tabulated there.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <analysis/delay/teleoperation_lk.hpp>
#include <lmi/expression.hpp>
#include <lmi/problem.hpp>
#include <sdp/definiteness.hpp>

#include "bound_model.hpp"

namespace delaylmi::analysis::delay {

namespace {

using Eigen::MatrixXd;
using lmi::Expr;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_matrix(const MatrixXd& M, Index n, const char* name, bool symmetric) {
  if (M.rows() != n || M.cols() != n) {
    throw std::invalid_argument(
        fmt::format("{}: {}×{}, expected {}×{}", name, M.rows(), M.cols(), n, n));
  }
  if (!M.allFinite()) throw std::invalid_argument(fmt::format("{}: contains NaN or Inf", name));
  if (symmetric && !M.isApprox(M.transpose(), 1e-12)) {
    throw std::invalid_argument(fmt::format("{}: not symmetric", name));
  }
}

// The vertex set 𝒟: 2^n diagonal 0/1 matrices (bit i of the index = entry i).
std::vector<MatrixXd> vertices(Index n) {
  std::vector<MatrixXd> out;
  for (Index mask = 0; mask < (Index{1} << n); ++mask) {
    MatrixXd D = MatrixXd::Zero(n, n);
    for (Index i = 0; i < n; ++i) D(i, i) = ((mask >> i) & 1) != 0 ? 1.0 : 0.0;
    out.push_back(D);
  }
  return out;
}

std::string vertex_name(const MatrixXd& D) {
  std::string s;
  for (Index i = 0; i < D.rows(); ++i) s += D(i, i) != 0.0 ? '1' : '0';
  return s;
}

// Everything the three problems share: variables, the LMIs (8), (9), (10) and positivity.
// Constraints are known by their index in p.constraints(), the order of lmi::Result::checks.
struct Model {
  lmi::Problem p;
  std::vector<std::size_t> margined;      // constraints of the form E − t·I ⪰ 0
  std::optional<std::size_t> margin_cap;  // t ≤ 1 (with t)
  std::optional<lmi::Variable> t;
  lmi::Variable W, Z, R, Rm, Rs;

  [[nodiscard]] bool is_margined(std::size_t i) const {
    return std::find(margined.begin(), margined.end(), i) != margined.end();
  }
  [[nodiscard]] bool is_margin_cap(std::size_t i) const { return margin_cap == i; }
};

// Adds E − t·I ⪰ 0 (margin form) or E ⪰ 0 (no t).
void add_margined(Model& m, const std::string& name, const Expr& E) {
  if (m.t) {
    m.margined.push_back(m.p.constraints().size());
    m.p.add(name, E - lmi::times_identity(*m.t, E.rows()) >= 0.0);
  } else {
    m.p.add(name, E >= 0.0);
  }
}

Model build(const TeleoperationLmiData& data,
            const Delays& dl,
            const LkOptions& o,
            bool with_margin) {
  data.validate();
  const Index n = data.dof();
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd O = MatrixXd::Zero(n, n);
  const double d2 = dl.d2;
  const double dm2 = dl.dm2;
  const double ds2 = dl.ds2;
  Model m{lmi::Problem{}, {}, std::nullopt, std::nullopt, {}, {}, {}, {}, {}};
  lmi::Problem& p = m.p;
  m.W = p.symmetric(n, "W");
  m.Z = p.symmetric(n, "Z");
  m.R = p.symmetric(n, "R");
  m.Rm = p.symmetric(n, "Rm");
  m.Rs = p.symmetric(n, "Rs");
  const lmi::Variable &W = m.W, &Z = m.Z, &R = m.R, &Rm = m.Rm, &Rs = m.Rs;
  std::optional<lmi::Variable> X1, X2, Y1, Y2, Y;
  if (o.lemma == Lemma::kImproved) {
    X1 = p.symmetric(2 * n, "X1");
    X2 = p.symmetric(2 * n, "X2");
    Y1 = p.full(2 * n, 2 * n, "Y1");
    Y2 = p.full(2 * n, 2 * n, "Y2");
  } else {
    Y = p.full(2 * n, 2 * n, "Y");
  }
  const auto Hkm = p.full(n, n, "Hkm");
  const auto Hks = p.full(n, n, "Hks");
  const auto Ham = p.full(n, n, "Ham");
  const auto Has = p.full(n, n, "Has");
  if (with_margin) m.t = p.scalar("t");

  // R̃ = diag(R, 3R).
  const Expr Rt = lmi::block_diagonal({R, 3.0 * R});

  // Υ (4n×9n): rows act on the e-blocks 5..9 of ξ.
  MatrixXd Ups = MatrixXd::Zero(4 * n, 9 * n);
  auto put = [&](Index br, Index bc, double s) { Ups.block(br * n, bc * n, n, n) = s * I; };
  put(0, 4, 1), put(0, 5, -1);
  put(1, 4, 1), put(1, 5, 1), put(1, 7, -2);
  put(2, 5, 1), put(2, 6, -1);
  put(3, 5, 1), put(3, 6, 1), put(3, 8, -2);

  // Φ(α) for α ∈ {0, 1} (the delay-dependent reciprocally convex bound).
  auto Phi = [&](int alpha) -> Expr {
    if (o.lemma == Lemma::kClassical) return lmi::block_matrix({{Rt, *Y}, {lmi::star, Rt}});
    if (alpha == 0) return lmi::block_matrix({{Rt + *X1, *Y2}, {lmi::star, Rt}});
    return lmi::block_matrix({{Rt, *Y1}, {lmi::star, Rt + *X2}});
  };
  const Expr Phi0 = Phi(0);
  const Expr Phi1 = Phi(1);
  const MatrixXd UpsT = Ups.transpose();
  const Expr UPU0 = UpsT * Phi0 * Ups;
  const Expr UPU1 = UpsT * Phi1 * Ups;

  // LMI (10): Θ(D, ḋ) − Υᵀ Φ(α) Υ ≺ 0 at every vertex.
  const std::vector<MatrixXd> Ds = vertices(n);
  std::vector<std::pair<MatrixXd, MatrixXd>> pairs;  // (D for master, D for slave)
  for (const MatrixXd& Dm : Ds) {
    if (o.independent_vertices) {
      for (const MatrixXd& Dsl : Ds) pairs.emplace_back(Dm, Dsl);
    } else {
      pairs.emplace_back(Dm, Dm);
    }
  }
  const std::vector<Index> sizes(9, n);
  for (const auto& [Dm, Dsl] : pairs) {
    const MatrixXd Dmn = I - Dm;
    const MatrixXd Dsn = I - Dsl;
    const Expr Am = Expr(MatrixXd(-Dm * data.alpha_m)) + Dmn * Ham;   // −D αm + D⁻ Hαm
    const Expr As = Expr(MatrixXd(-Dsl * data.alpha_s)) + Dsn * Has;  // −D αs + D⁻ Hαs
    const Expr Khm = Expr(MatrixXd(-Dm * data.K_m)) + Dmn * Hkm;      // −D Km + D⁻ Hkm
    const Expr Khs = Expr(MatrixXd(Dsl * data.K_s)) + Dsn * Hks;      // +D Ks + D⁻ Hks
    for (const double ddot : {data.mu1, data.mu2}) {
      const Expr Theta = lmi::symmetric_block_matrix(sizes,
                                                     {
                                                         {1, 1, He(Am) + d2 * d2 * R + dm2 * Rm},
                                                         {1, 2, -(d2 * d2) * R},
                                                         {1, 4, Khm},
                                                         {1, 5, Khm + W},
                                                         {2, 2, He(As) + d2 * d2 * R + ds2 * Rs},
                                                         {2, 3, -Khs},
                                                         {2, 5, Khs - W},
                                                         {3, 3, -(1.0 / dm2) * Rm},
                                                         {4, 4, -(1.0 / ds2) * Rs},
                                                         {6, 6, (1.0 - ddot) * Z},
                                                         {7, 7, -Z},
                                                     });
      for (const int alpha : {0, 1}) {
        const std::string name =
            o.independent_vertices
                ? fmt::format("lmi10[Dm={},Ds={},ddot={},alpha={}]",
                              vertex_name(Dm),
                              vertex_name(Dsl),
                              ddot,
                              alpha)
                : fmt::format("lmi10[D={},ddot={},alpha={}]", vertex_name(Dm), ddot, alpha);
        add_margined(m, name, -(Theta - (alpha == 0 ? UPU0 : UPU1)));
      }
    }
  }

  // Positivity: W, Z, R, Rm, Rs ≻ 0, X1, X2 ≻ 0 (margined); in the δ problem ⪰ 0.
  add_margined(m, "W_pos", W);
  add_margined(m, "Z_pos", Z);
  add_margined(m, "R_pos", R);
  add_margined(m, "Rm_pos", Rm);
  add_margined(m, "Rs_pos", Rs);
  if (o.lemma == Lemma::kImproved) {
    if (o.strictness.margin_on_X) {
      add_margined(m, "X1_pos", *X1);
      add_margined(m, "X2_pos", *X2);
    } else {
      p.add("X1_pos", *X1 >= 0.0);
      p.add("X2_pos", *X2 >= 0.0);
    }
  }

  // LMI (8): the lemma's condition (with R̃ − X, the sound sign; docs/teleoperation.md §2).
  if (o.lemma == Lemma::kImproved) {
    p.add("lmi8a", lmi::block_matrix({{Rt - *X1, -*Y1}, {lmi::star, Rt}}) >= 0.0);
    p.add("lmi8b", lmi::block_matrix({{Rt, -*Y2}, {lmi::star, Rt - *X2}}) >= 0.0);
  } else {
    p.add("lmi8", lmi::block_matrix({{Rt, *Y}, {lmi::star, Rt}}) >= 0.0);
  }

  // LMI (9): [[S_i², h_i], [*, Q]] ⪰ 0, Q = diag(ϱm1 I, ϱs1 I, W), Hm = [Hαm, 0, Hkm],
  // Hs = [0, Hαs, Hks].
  if (o.include_lmi9) {
    const Expr Q =
        lmi::block_diagonal({Expr(MatrixXd(data.rho_m1 * I)), Expr(MatrixXd(data.rho_s1 * I)), W});
    const Expr Hm = lmi::hcat({Ham, Expr(O), Hkm});
    const Expr Hs = lmi::hcat({Expr(O), Has, Hks});
    for (Index i = 0; i < n; ++i) {
      const double S2 = data.saturation[i] * data.saturation[i];
      p.add(fmt::format("lmi9[master,{}]", i + 1),
            lmi::block_matrix({{Expr(S2), Hm.block(i, 0, 1, 3 * n)}, {lmi::star, Q}}) >= 0.0);
      p.add(fmt::format("lmi9[slave,{}]", i + 1),
            lmi::block_matrix({{Expr(S2), Hs.block(i, 0, 1, 3 * n)}, {lmi::star, Q}}) >= 0.0);
    }
  }
  if (m.t) {
    m.margin_cap = p.constraints().size();
    p.add("t_at_most_1", *m.t <= 1.0);
    p.maximize(*m.t);
  }
  return m;
}

}  // namespace

lmi::SolveOptions LkOptions::default_solve_options() {
  lmi::SolveOptions o;
  o.sdp.tol_gap_rel = 1e-11;
  o.sdp.tol_feas_rel = 1e-11;
  o.proof = sdp::ProofOptions{};  // with the exact fallback: the verdict rests on the proofs
  return o;
}

std::string to_string(Lemma l) { return l == Lemma::kImproved ? "improved" : "classical"; }
std::string to_string(DelayConvention c) {
  return c == DelayConvention::kTotal ? "total" : "per-channel";
}

void TeleoperationLmiData::validate() const {
  const Index n = K_m.rows();
  if (n < 1) throw std::invalid_argument("K_m: empty gain matrix");
  check_matrix(alpha_m, n, "alpha_m", true);
  check_matrix(alpha_s, n, "alpha_s", true);
  check_matrix(K_m, n, "K_m", true);
  check_matrix(K_s, n, "K_s", true);
  if (saturation.size() != n || !saturation.allFinite() || !(saturation.minCoeff() > 0)) {
    throw std::invalid_argument(fmt::format("saturation: expected {} finite values > 0", n));
  }
  for (const auto& [v, name] : {std::pair{rho_m1, "rho_m1"}, std::pair{rho_s1, "rho_s1"}}) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("{} = {}: expected > 0", name, v));
  }
  if (!std::isfinite(mu1) || !std::isfinite(mu2) || !(mu1 <= mu2)) {
    throw std::invalid_argument(
        fmt::format("delay rate bounds mu = [{}, {}]: expected finite mu1 ≤ mu2", mu1, mu2));
  }
}

Delays delays_for(double reported, DelayConvention c) {
  if (!(reported > 0) || !std::isfinite(reported)) {
    throw std::invalid_argument(fmt::format("delay {}: expected a finite value > 0", reported));
  }
  Delays d;
  d.reported = reported;
  if (c == DelayConvention::kTotal) {
    d.d2 = reported;
    d.dm2 = d.ds2 = reported / 2;
  } else {
    d.dm2 = d.ds2 = reported;
    d.d2 = 2 * reported;
  }
  return d;
}

lmi::Problem margin_problem(const TeleoperationLmiData& data,
                            const Delays& d,
                            const LkOptions& options) {
  return build(data, d, options, true).p;
}

namespace {

// The proved margin: every strict LMI E_k satisfies λmin(E_k) > 0 (≥ ε with a fixed margin) for
// the exact matrices at the returned point, and every other constraint is proved. A margined
// constraint is E_k − t·I ⪰ 0 with t = y_t exactly, so λmin(E_k) ≥ b is λmin(E_k − t·I) ≥ b − t.
std::optional<double> proved_margin(const Model& m, const lmi::Result& r, double eps) {
  const double t = r.value(*m.t)(0, 0);
  double margin = HUGE_VAL;
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const lmi::ConstraintCheck& c = r.checks[i];
    if (m.is_margin_cap(i)) continue;
    if (!m.is_margined(i)) {
      if (c.proof != sdp::Verdict::kProved) return std::nullopt;
      continue;
    }
    const lmi::Expr& e = m.p.constraints()[i].expr;
    // Threshold b − t with b = ε or b = 0 (strictly); ε − t rounded up two ulps, so that the
    // proved bound implies λmin(E_k) ≥ ε for the exact difference too. −t is exact.
    const double threshold =
        eps > 0 ? std::nextafter(std::nextafter(eps - t, HUGE_VAL), HUGE_VAL) : -t;
    const sdp::DefinitenessProof proof =
        sdp::prove_eigenvalue_bound(e.constant(), e.coefficients(), *r.y, threshold, eps <= 0);
    if (proof.verdict != sdp::Verdict::kProved) return std::nullopt;
    // λmin(E_k) ≥ lower_bound + t, rounded down.
    margin = std::min(margin, std::nextafter(std::nextafter(proof.lower_bound + t, -HUGE_VAL),
                                             -HUGE_VAL));
  }
  if (eps > 0 ? !(margin >= eps) : !(margin > 0)) {
    // The proofs imply the bound even where the rounded sum above falls a hair below it.
    margin = eps > 0 ? eps : std::nextafter(0.0, 1.0);
  }
  return margin;
}

}  // namespace

DelayTest test_delay(const TeleoperationLmiData& data, double reported, const LkOptions& options) {
  DelayTest out;
  out.delays = delays_for(reported, options.convention);
  const auto t0 = std::chrono::steady_clock::now();
  const Model m = build(data, out.delays, options, true);
  const lmi::CompiledProblem compiled = lmi::compile(m.p);
  out.compile_seconds = seconds_since(t0);
  out.scalar_variables = compiled.size.used_scalar_variables;
  out.blocks = compiled.size.block_summary();
  // A verified positive margin is a certificate whatever the solver's status, so the retry
  // with shorter steps (lmi::SolveOptions) is only worth its time when that is missing.
  lmi::SolveOptions once = options.solve;
  once.retry_with_shorter_steps = false;
  lmi::Result r = lmi::solve(m.p, compiled, once);
  const bool conclusive = r.status == lmi::Status::kOptimal || r.status == lmi::Status::kInfeasible;
  if (!conclusive && options.solve.retry_with_shorter_steps) {
    const double first_seconds = r.solve_seconds + r.check_seconds;
    bool verified_positive = r.y.has_value() && !r.checks.empty();
    if (verified_positive) {
      const double t = r.value(*m.t)(0, 0);
      for (std::size_t i = 0; i < r.checks.size(); ++i) {
        const lmi::ConstraintCheck& c = r.checks[i];
        if (m.is_margined(i) ? !(c.min_eigenvalue + t > options.strictness.epsilon)
                             : (!c.satisfied && !m.is_margin_cap(i))) {
          verified_positive = false;
        }
      }
    }
    if (!verified_positive) {
      r = lmi::solve(m.p, compiled, options.solve);
      r.solve_seconds += first_seconds;
    }
  }
  out.solve_seconds = r.solve_seconds + r.check_seconds;
  out.status = r.status;
  out.message = r.message;
  out.checks = r.checks;
  if (!r.y) return out;
  const double t = r.value(*m.t)(0, 0);
  out.margin = t;
  if (r.sdp_status == sdp::Status::kOptimal) out.margin_upper_bound = r.sdp_info.primal_objective;
  // Verified margin: min λmin(E_k) over the margined LMIs (E_k − t·I was checked).
  double verified = HUGE_VAL;
  bool others_ok = true;
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const lmi::ConstraintCheck& c = r.checks[i];
    if (m.is_margined(i)) {
      verified = std::min(verified, c.min_eigenvalue + t);
    } else if (!m.is_margin_cap(i)) {
      others_ok = others_ok && c.satisfied;
    }
  }
  out.verified_margin = verified;
  const double eps = options.strictness.epsilon;
  out.numerically_feasible = others_ok && (eps > 0 ? verified >= eps : verified > 0);
  out.proved_margin = proved_margin(m, r, eps);
  out.proved_feasible = out.proved_margin.has_value();
  out.feasible = options.decide_on == Evidence::kProved ? out.proved_feasible
                                                         : out.numerically_feasible;
  return out;
}

MaxDelayResult max_delay(const TeleoperationLmiData& data,
                         const LkOptions& options,
                         const BisectionSettings& b,
                         const std::function<void(const BisectionStep&)>& progress) {
  if (!(b.start_delay > 0) || !(b.tolerance > 0) || !(b.max_delay > b.start_delay)) {
    throw std::invalid_argument(
        fmt::format("bisection settings: start {} s, tolerance {} s, cap {} s "
                    "(expected 0 < start < cap, tolerance > 0)",
                    b.start_delay,
                    b.tolerance,
                    b.max_delay));
  }
  MaxDelayResult out;
  int step = 0;
  auto run = [&](double delay, const char* phase) {
    const auto t0 = std::chrono::steady_clock::now();
    DelayTest t = test_delay(data, delay, options);
    BisectionStep s;
    s.step = ++step;
    s.delay = delay;
    s.margin = t.verified_margin;
    s.proved_margin = t.proved_margin;
    s.feasible = t.feasible;
    s.proved = t.proved_feasible;
    if (t.proved_feasible && (!out.max_delay_proved || delay > *out.max_delay_proved))
      out.max_delay_proved = delay;
    if (t.numerically_feasible && (!out.max_delay_numeric || delay > *out.max_delay_numeric))
      out.max_delay_numeric = delay;
    s.seconds = seconds_since(t0);
    s.phase = phase;
    out.solve_seconds += s.seconds;
    out.steps.push_back(s);
    if (progress) progress(s);
    return t;
  };
  DelayTest lo_t = run(b.start_delay, "start");
  if (!lo_t.feasible) {
    out.message = fmt::format(
        "not feasible at the start delay {} s ({}): no bound", b.start_delay, lo_t.message);
    out.above_bound = lo_t;
    out.infeasible_above = b.start_delay;
    return out;
  }
  double lo = b.start_delay;
  double hi = 2 * lo;
  DelayTest hi_t;
  Bracket bracket(b.method, lo, lo_t.verified_margin.value_or(0.0));
  for (;;) {
    hi_t = run(hi, "expand");
    if (!hi_t.feasible) break;
    lo = hi;
    lo_t = hi_t;
    bracket.certify(lo, lo_t.verified_margin.value_or(0.0));
    if (hi >= b.max_delay || step >= b.max_steps) {
      out.max_delay = lo;
      out.at_bound = lo_t;
      out.message = fmt::format("feasible up to the cap {} s: no upper bound found", b.max_delay);
      return out;
    }
    hi = std::min(2 * hi, b.max_delay);
  }
  bracket.fail(hi, hi_t.verified_margin);
  bracket.start_refining();
  const char* phase = b.method == SearchMethod::kBisection ? "bisect" : "refine";
  while (hi - lo > b.tolerance && step < b.max_steps) {
    const double x = bracket.next(0.45 * b.tolerance);
    DelayTest mt = run(x, phase);
    if (mt.feasible) {
      lo = x;
      lo_t = std::move(mt);
      bracket.certify(lo, lo_t.verified_margin.value_or(0.0));
    } else {
      hi = x;
      hi_t = std::move(mt);
      bracket.fail(hi, hi_t.verified_margin);
    }
  }
  out.found = hi - lo <= b.tolerance;
  out.max_delay = lo;
  out.infeasible_above = hi;
  out.at_bound = std::move(lo_t);
  out.above_bound = std::move(hi_t);
  out.message =
      out.found
          ? fmt::format("bracket [{:.6g}, {:.6g}] s after {} SDPs", lo, hi, step)
          : fmt::format("stopped after {} SDPs with bracket [{:.6g}, {:.6g}] s", step, lo, hi);
  return out;
}

DoaResult domain_of_attraction(const TeleoperationLmiData& data,
                               double reported,
                               const LkOptions& options) {
  DoaResult out;
  out.delays = delays_for(reported, options.convention);
  const Delays& d = out.delays;
  Model m = build(data, d, options, false);
  lmi::Problem& p = m.p;
  std::array<lmi::Variable, 5> w;
  const std::array<const lmi::Variable*, 5> mats{&m.W, &m.Z, &m.Rm, &m.Rs, &m.R};
  const std::array<const char*, 5> names{
      "omega1_W", "omega2_Z", "omega3_Rm", "omega4_Rs", "omega5_R"};
  out.weights = {1.0, d.d2, 0.5 * d.dm2 * d.dm2, 0.5 * d.ds2 * d.ds2, 0.5 * d.d2 * d.d2 * d.d2};
  Expr objective(0.0);
  for (std::size_t k = 0; k < 5; ++k) {
    w[k] = p.scalar(fmt::format("omega{}", k + 1));
    p.add_lambda_max_bound(names[k], *mats[k], w[k]);
    objective += out.weights[k] * w[k].expr;
  }
  p.minimize(objective);
  const lmi::Result r = lmi::solve(p, options.solve);
  out.status = r.status;
  out.message = r.message;
  out.checks = r.checks;
  out.solve_seconds = r.compile_seconds + r.solve_seconds + r.check_seconds;
  if (!r.y) return out;
  for (std::size_t k = 0; k < 5; ++k) {
    out.omega[k] = r.value(w[k])(0, 0);
    out.contributions[k] = out.weights[k] * out.omega[k];
  }
  out.omega_bar = *r.objective;
  out.rho2_term = options.include_rho2 ? data.rho_m2 + data.rho_s2 : 0.0;
  out.optimal = r.status == lmi::Status::kOptimal;
  out.certified = !r.checks.empty() &&
                  std::all_of(r.checks.begin(), r.checks.end(), [](const lmi::ConstraintCheck& c) {
                    return c.satisfied;
                  });
  if (out.omega_bar + out.rho2_term > 0)
    out.delta_max = 1.0 / std::sqrt(out.omega_bar + out.rho2_term);
  // Any point whose LMIs all hold gives a valid estimate, whether or not the solver also
  // certified optimality (as for `certified` above).
  out.proved = !r.checks.empty() &&
               std::all_of(r.checks.begin(), r.checks.end(), [](const lmi::ConstraintCheck& c) {
                 return c.proof == sdp::Verdict::kProved;
               });
  if (out.proved) {
    // ω̄ at a proved feasible point bounds the optimum from above; rounded up term by term
    // (at most 11 non-negative roundings: the factor covers them), then δmax rounded down.
    double omega_up = out.rho2_term;
    for (std::size_t k = 0; k < 5; ++k) omega_up += std::abs(out.contributions[k]);
    omega_up *= 1 + 64 * std::numeric_limits<double>::epsilon();
    if (omega_up > 0)
      out.delta_max_proved = std::nextafter(1.0 / std::sqrt(omega_up), 0.0) *
                             (1 - 4 * std::numeric_limits<double>::epsilon());
  }
  return out;
}

std::vector<std::pair<double, std::optional<double>>> margin_curve(
    const TeleoperationLmiData& data, const LkOptions& options, const std::vector<double>& delays) {
  std::vector<std::pair<double, std::optional<double>>> out;
  out.reserve(delays.size());
  for (const double d : delays) out.emplace_back(d, test_delay(data, d, options).verified_margin);
  return out;
}

}  // namespace delaylmi::analysis::delay
