// Rows of `delaylmi reproduce` for the state-space design of the seed plants (issue 7): the
// table-tennis arm and the DC-motor joint, published (or spec) values vs computed now.
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include <analysis/statespace/dc_motor_joint.hpp>
#include <analysis/statespace/discretization.hpp>
#include <analysis/statespace/lqr.hpp>
#include <analysis/statespace/observer.hpp>
#include <analysis/statespace/placement.hpp>
#include <analysis/statespace/planar_arm.hpp>
#include <analysis/statespace/poles.hpp>
#include <analysis/statespace/recursive_least_squares.hpp>
#include <analysis/statespace/step_response.hpp>
#include <analysis/statespace/structure.hpp>
#include <analysis/statespace/transfer_function.hpp>
#include <problems/arm_joint/dc_motor_joint.hpp>
#include <problems/arm_joint/table_tennis_arm.hpp>

#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {
namespace {

namespace ss = analysis::statespace;
namespace aj = problems::arm_joint;
using Complex = std::complex<double>;

// `v` with as many digits as `p` was printed with.
std::string format_like(const aj::PrintedNumber& p, double v) {
  if (std::isinf(p.value) || std::isinf(v))
    return std::isinf(v) ? (v > 0 ? "Inf" : "-Inf") : fmt::format("{:g}", v);
  const auto e = p.text.find_first_of("eE");
  const std::string mantissa = p.text.substr(0, e);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  if (e == std::string::npos) return fmt::format("{:.{}f}", v, decimals);
  std::string s = fmt::format("{:.{}e}", v, decimals);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"e+0", "e"}, {"e-0", "e-"}, {"e+", "e"}}) {
    const auto at = s.find(from);
    if (at != std::string::npos) {
      s.replace(at, from.size(), to);
      break;
    }
  }
  return s;
}

class Rows {
 public:
  explicit Rows(std::string group) : group_(std::move(group)) {}

  void real(const std::string& quantity,
            const std::vector<aj::PrintedNumber>& published,
            const std::vector<double>& computed,
            const std::string& note,
            double seconds) {
    Row r{group_, quantity, "", "", Status::kOk, "", seconds, note};
    if (computed.size() != published.size()) r.status = Status::kFailed;
    for (std::size_t i = 0; i < published.size() && i < computed.size(); ++i) {
      if (i > 0) {
        r.published += ", ";
        r.computed += ", ";
      }
      r.published += published[i].text;
      r.computed += format_like(published[i], computed[i]);
      if (!published[i].matches(computed[i])) r.status = Status::kDiffers;
    }
    rows_.push_back(std::move(r));
  }

  // Published poles (Im ≥ 0, conjugate implied) against the nearest computed ones.
  void poles(const std::string& quantity,
             const std::vector<aj::PrintedComplex>& published,
             const std::vector<Complex>& computed,
             const std::string& note,
             double seconds) {
    Row r{group_, quantity, "", "", Status::kOk, "", seconds, note};
    for (std::size_t i = 0; i < published.size(); ++i) {
      const Complex want(published[i].re.value, published[i].im.value);
      const Complex* best = nullptr;
      for (const auto& c : computed) {
        if (c.imag() >= 0 && (best == nullptr || std::abs(c - want) < std::abs(*best - want)))
          best = &c;
      }
      const std::string sep = i ? "; " : "";
      const bool pair = published[i].im.value != 0;
      r.published += sep + published[i].re.text + (pair ? "±" + published[i].im.text + "i" : "");
      if (best == nullptr) {
        r.status = Status::kFailed;
        continue;
      }
      r.computed += sep + format_like(published[i].re, best->real()) +
                    (pair ? "±" + format_like(published[i].im, best->imag()) + "i" : "");
      if (!published[i].re.matches(best->real()) || !published[i].im.matches(best->imag()))
        r.status = Status::kDiffers;
    }
    rows_.push_back(std::move(r));
  }

  void note_only(const std::string& quantity,
                 const std::string& published,
                 const std::string& computed,
                 Status status,
                 const std::string& reason,
                 const std::string& note) {
    rows_.push_back({group_, quantity, published, computed, status, reason, 0, note});
  }

  std::vector<Row> take() { return std::move(rows_); }

 private:
  std::string group_;
  std::vector<Row> rows_;
};

template <typename F>
double timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return seconds_since(t0);
}

std::vector<double> entries(const Eigen::MatrixXd& M) { return {M.data(), M.data() + M.size()}; }

void arm_rows(Rows& rows) {
  const aj::ArmDataSet d = aj::default_arm_data();
  const ss::StateSpace code = aj::arm_force_model(d.with_g(d.g_code));
  const ss::StateSpace design = aj::arm_force_model(d.with_g(d.g_design));
  const auto& pub = d.published;
  const auto& spec = d.spec;

  std::vector<Complex> poles;
  double t = timed([&] { poles = ss::eigenvalues(code.A); });
  rows.poles("open-loop poles (Table 1)", pub.complex_at("open_loop_poles"), poles, "g = 9.81", t);
  std::vector<double> zeta, tau;
  for (const auto& p : pub.complex_at("open_loop_poles")) {
    const auto best = ss::nearest_upper_pole(poles, Complex(p.re.value, p.im.value));
    if (!best) break;  // no pole with Im >= 0: the rows below then differ in length
    const ss::PoleInfo info = ss::pole_info(*best);
    zeta.push_back(info.damping);
    tau.push_back(info.time_constant);
  }
  rows.real("damping zeta (Table 1)",
            pub.at("open_loop_damping"),
            zeta,
            "MATLAB damp: zeta = -cos(angle p)",
            0);
  rows.real("time constant tau [s] (Table 1)", pub.at("open_loop_time_constant"), tau, "", 0);

  const ss::StateSpace full = aj::arm_model(d.parameters);
  const char* inputs[] = {"F", "T1", "T2"};
  const std::pair<const char*, Eigen::Index> outputs[] = {{"x", 0}, {"theta1", 2}, {"theta2", 4}};
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (const auto& [name, state] : outputs) {
      ss::StateSpace s = full;
      s.C = Eigen::MatrixXd::Zero(1, 6);
      s.C(0, state) = 1;
      ss::TransferFunction tf;
      t = timed([&] { tf = ss::transfer_function(s, i, 0); });
      if (i == 0 && state == 0) {
        rows.real(
            "den(s) (eq. 6.1)", pub.at("denominator"), entries(tf.denominator), "s^6 .. s^0", t);
      }
      const std::string key = std::string("num_") + inputs[i] + "_" + name;
      rows.real(fmt::format("numerator G_{}->{} (App. B)", inputs[i], name),
                pub.at(key),
                entries(tf.numerator.tail(5)),
                "s^4 .. s^0; 0 = exactly zero (spec)",
                t);
      if (i == 0 && state == 0) {
        rows.poles("zeros of G_F->x (Table 5)",
                   pub.complex_at("zeros_F_x"),
                   ss::transfer_zeros(tf),
                   "",
                   0);
      }
    }
  }
  Eigen::VectorXd rounded(6);
  for (Eigen::Index k = 0; k < 6; ++k)
    rounded(k) = pub.at("denominator")[static_cast<std::size_t>(k)].value;
  const Eigen::MatrixXd R = ss::routh_array(rounded);
  rows.real("Routh rows s^3..s^0 (Table 2)",
            pub.at("routh_rounded"),
            {R(2, 0), R(2, 1), R(3, 0), R(3, 1), R(4, 0), R(5, 0)},
            "from the 4-digit rounded den(s)/s, as the report",
            0);
  const Eigen::VectorXd col = ss::routh_first_column(ss::characteristic_polynomial(code.A).head(6));
  rows.real("Routh first column s^3..s^1, exact",
            spec.at("routh_exact"),
            {col(2), col(3), col(4)},
            "spec value",
            0);
  const ss::RankReport rc = ss::numerical_rank(ss::controllability_matrix(code.A, code.B));
  const ss::RankReport ro = ss::numerical_rank(ss::observability_matrix(code.A, code.C));
  rows.real("rank ctrb(A,B), obsv(A,C) (eq. 6.2)",
            {pub.at("ctrb_rank")[0], pub.at("obsv_rank")[0]},
            {static_cast<double>(rc.rank), static_cast<double>(ro.rank)},
            "SVD, tol = max(size)*eps*sigma_1",
            0);
  rows.real("cond ctrb, cond obsv",
            {spec.at("ctrb_condition")[0], spec.at("obsv_condition")[0]},
            {rc.condition_number, ro.condition_number},
            "spec value (2-norm)",
            0);
  rows.note_only("Phi_open, Phi_alocacao, Phi_LQ (36 entries each)",
                 "-",
                 "computable (expm)",
                 Status::kNotCompared,
                 "",
                 "the 108 printed entries are not copied in the spec");

  ss::PlacementResult k98, k981;
  t = timed([&] { k98 = ss::place(design.A, design.B, d.place_poles); });
  rows.real("K_ap, poles -2±6i, -3±4i, -8, -10",
            pub.at("K_place"),
            entries(k98.K),
            "g = 9.8 (docs/statespace.md §3)",
            t);
  t = timed([&] { k981 = ss::place(code.A, code.B, d.place_poles); });
  rows.real("K_ap with g = 9.81",
            spec.at("K_place"),
            entries(k981.K),
            "spec value; not the printed one",
            t);

  const Eigen::MatrixXd Q = d.lqr_Q_scale * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd Rw = d.lqr_R * Eigen::MatrixXd::Identity(1, 1);
  ss::LqrResult l98, l981;
  t = timed([&] { l98 = ss::lqr(design.A, design.B, Q, Rw); });
  rows.real("K_LQ (Q = 15 I, R = 1)",
            pub.at("K_lqr"),
            entries(l98.K),
            fmt::format("g = 9.8; Riccati residual {:.1e}", l98.riccati_residual_rel),
            t);
  rows.poles("LQ closed-loop poles", pub.complex_at("lqr_poles"), l98.closed_loop, "g = 9.8", 0);
  t = timed([&] { l981 = ss::lqr(code.A, code.B, Q, Rw); });
  rows.real("K_LQ with g = 9.81",
            spec.at("K_lqr"),
            entries(l981.K),
            "spec value; not the printed one",
            t);
  rows.poles(
      "LQ poles with g = 9.81", spec.complex_at("lqr_poles"), l981.closed_loop, "spec value", 0);

  ss::ObserverResult ob;
  t = timed([&] { ob = ss::place_observer(code.A, code.C, d.observer_ob1_poles); });
  double worst = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double ref = spec.at("L_ob1")[i].value;
    worst = std::max(worst, std::abs(ob.L(static_cast<Eigen::Index>(i), 0) - ref) / std::abs(ref));
  }
  rows.real(
      "observer OB1 (poles -21..-46)",
      spec.at("L_ob1"),
      entries(ob.L),
      fmt::format("spec (report prints none); max rel. error {:.1e} (spec allows ~1e-6)", worst),
      t);
  t = timed([&] { ob = ss::place_observer(code.A, code.C, d.observer_ob2_code_poles); });
  rows.real("observer OB2 (code: -6±4i, -8±8i, -10±2i)",
            spec.at("L_ob2_code"),
            entries(ob.L),
            "spec value",
            t);
  t = timed([&] { ob = ss::place_observer(code.A, code.C, d.observer_ob2_text_poles); });
  rows.real("observer OB2 (text: -6±4i, -8±1i, -10±2i)",
            spec.at("L_ob2_text"),
            entries(ob.L),
            "spec value",
            t);
  t = timed([&] {
    ob = ss::lq_observer(code.A,
                         code.C,
                         d.observer_lq_Q_scale * Eigen::MatrixXd::Identity(6, 6),
                         d.observer_lq_R * Eigen::MatrixXd::Identity(1, 1));
  });
  rows.real(
      "observer Ko_lq = lqr(A', C', 5I, 1)'", spec.at("L_lq"), entries(ob.L), "spec value", t);
  rows.poles("eig(A - Ko_lq C)", spec.complex_at("L_lq_poles"), ob.error_poles, "spec value", 0);
  rows.note_only("sizing: 1.18 m/s within 0.018 s, < 30 cm",
                 "1.18, 0.018, 0.30",
                 "-",
                 Status::kNotReproducible,
                 "(docs/statespace.md §3)",
                 "read off a figure whose case is unclear");
}

void joint_rows(Rows& rows) {
  const aj::JointDataSet d = aj::default_joint_data();
  const auto& p = d.published;
  rows.real("K [rad/(V s)], Tm [s]",
            {p.at("motor_gain")[0], p.at("time_constant")[0]},
            {d.joint.motor_gain(), d.joint.time_constant()},
            "",
            0);
  const ss::TransferFunction gp = ss::transfer_function(ss::joint_model(d.joint), 0, 0);
  std::vector<aj::PrintedNumber> gp_pub = p.at("Gp_numerator");
  for (const auto& x : p.at("Gp_denominator")) gp_pub.push_back(x);
  rows.real("Gp(s) = 0.5556 / (s (s + 7.744))",
            gp_pub,
            {gp.numerator(2), gp.denominator(0), gp.denominator(1), gp.denominator(2)},
            "num; den s^2..s^0",
            0);
  ss::StepMetrics gv;
  double t = timed(
      [&] { gv = ss::step_metrics(ss::joint_velocity_model(d.joint), 0, 0, d.step_t_final); });
  rows.real("Gv step: final, tau, tr, ts2%, ts5%",
            {p.at("Gv_final_value")[0],
             p.at("Gv_tau")[0],
             p.at("Gv_rise_time")[0],
             p.at("Gv_settling_2")[0],
             p.at("Gv_settling_5")[0]},
            {gv.final_value,
             d.joint.time_constant(),
             gv.rise_time.value_or(NAN),
             gv.settling_time_2.value_or(NAN),
             gv.settling_time_5.value_or(NAN)},
            gv.overshoot_percent == 0 ? "no overshoot" : "overshoot!",
            t);
  for (std::size_t i = 0; i < d.pd_omega_n.size(); ++i) {
    const double wn = d.pd_omega_n[i];
    ss::StepMetrics e, o;
    ss::PdDesign pd;
    t = timed([&] {
      pd = ss::pd_critical_damping(d.joint, wn);
      e = ss::step_metrics(pd.on_error, 0, 0, d.step_t_final);
      o = ss::step_metrics(pd.on_output, 0, 0, d.step_t_final);
    });
    rows.real(fmt::format("PD wn = {}: Kp, Kd", wn),
              {p.at("pd_Kp")[i], p.at("pd_Kd")[i]},
              {pd.Kp, pd.Kd},
              "critical damping",
              0);
    rows.real(fmt::format("PD wn = {}: Mp%, tp, tr, ts2%, ts5%", wn),
              {p.at("pd_overshoot")[i],
               p.at("pd_peak_time")[i],
               p.at("pd_rise_time")[i],
               p.at("pd_settling_2")[i],
               p.at("pd_settling_5")[i]},
              {e.overshoot_percent,
               e.peak_time.value_or(NAN),
               e.rise_time.value_or(NAN),
               e.settling_time_2.value_or(NAN),
               e.settling_time_5.value_or(NAN)},
              "PD on the error",
              t);
    rows.real(fmt::format("PD wn = {}, D on output: tr, ts2%, ts5%", wn),
              {p.at("pd_output_rise_time")[i],
               p.at("pd_output_settling_2")[i],
               p.at("pd_output_settling_5")[i]},
              {o.rise_time.value_or(NAN),
               o.settling_time_2.value_or(NAN),
               o.settling_time_5.value_or(NAN)},
              "no zero",
              0);
  }
  const ss::PdDesign pd30 = ss::pd_critical_damping(d.joint, 30.0, d.pd_omega_r);
  const ss::TransferFunction tf30 = ss::transfer_function(pd30.on_error, 0, 0);
  rows.real("wn_min for Kd > 0; PD zero; T(s) num (wn = 30)",
            {p.at("pd_min_omega_n")[0],
             p.at("pd_zero")[0],
             p.at("pd_T_numerator")[0],
             p.at("pd_T_numerator")[1]},
            {pd30.min_omega_n, pd30.zero, tf30.numerator(1), tf30.numerator(2)},
            "omega_r = 60",
            0);

  const ss::PlanarArm plant{
      d.ct_masses[0], d.ct_masses[1], d.ct_lengths[0], d.ct_lengths[1], d.ct_g};
  ss::PlanarArm model = plant;
  model.m1 *= d.ct_model_mass_factor;
  model.m2 *= d.ct_model_mass_factor;
  const ss::Reference ref{[](double s) { return Eigen::Vector2d(std::sin(s), std::cos(s)); },
                          [](double s) { return Eigen::Vector2d(std::cos(s), -std::sin(s)); },
                          [](double s) { return Eigen::Vector2d(-std::sin(s), -std::cos(s)); }};
  ss::ComputedTorqueRun run;
  t = timed([&] {
    run = ss::simulate_computed_torque(plant,
                                       model,
                                       d.ct_Kp * Eigen::Matrix2d::Identity(),
                                       d.ct_Kd * Eigen::Matrix2d::Identity(),
                                       ref,
                                       Eigen::Vector2d(d.ct_e0[0], d.ct_e0[1]),
                                       Eigen::Vector2d(d.ct_edot0[0], d.ct_edot0[1]),
                                       d.ct_t_final,
                                       1e-3);
  });
  rows.real("computed torque, 0.8x masses: e(5)",
            p.at("ct_error"),
            {run.error(0), run.error(1)},
            fmt::format("2R arm, RK4 h = 1e-3, g = {} (not stated in the spec)", d.ct_g),
            t);

  const ss::StateSpace m = ss::joint_model(d.joint);
  const ss::Discretization z = ss::zoh(m.A, m.B, d.rls_sample_time);
  rows.real("ZOH F (T = 0.01)",
            p.at("rls_F"),
            {z.Phi(0, 0), z.Phi(0, 1), z.Phi(1, 0), z.Phi(1, 1)},
            "row-major",
            0);
  rows.real("ZOH G", p.at("rls_G"), {z.Gamma(0, 0), z.Gamma(1, 0)}, "", 0);
  Eigen::MatrixXd truth(3, 2);
  truth.topRows(2) = z.Phi.transpose();
  truth.row(2) = z.Gamma.transpose();
  std::vector<double> errors;
  t = timed([&] {
    for (const double rho : d.rls_rho) {
      ss::RecursiveLeastSquares rls(3, 2, rho, d.rls_p0);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
      for (int k = 0; k < d.rls_steps; ++k) {
        const double u = std::sin(0.05 * k) + 0.5 * std::sin(0.31 * k) + 0.25 * std::sin(1.7 * k);
        Eigen::VectorXd phi(3);
        phi << x, u;
        const Eigen::VectorXd next = z.Phi * x + z.Gamma * u;
        rls.update(phi, next);
        x = next;
      }
      errors.push_back((rls.theta() - truth).cwiseAbs().maxCoeff());
    }
  });
  rows.real("RLS max parameter error, rho = 1, 0.98",
            p.at("rls_max_error"),
            errors,
            "400 steps, P(0) = 1e6 I, corrected P update with 1/rho",
            t);
  const Eigen::MatrixXd K1 =
      ss::one_step_ahead_gain(z.Phi,
                              z.Gamma,
                              Eigen::Vector2d(d.osa_Q[0], d.osa_Q[1]).asDiagonal(),
                              d.osa_R * Eigen::MatrixXd::Identity(1, 1));
  rows.real(
      "one-step-ahead K1", p.at("osa_K"), {K1(0, 0), K1(0, 1)}, "Q = diag(100, 1), R = 1e-3", 0);
  const auto cl = ss::eigenvalues(z.Phi - z.Gamma * K1);
  rows.real("eig(F - G K1)", p.at("osa_poles"), {cl[0].real(), cl[1].real()}, "", 0);
}

}  // namespace

std::vector<Row> statespace_rows(const Options& /*options*/) {
  std::vector<Row> out;
  for (const auto& [group, produce] :
       {std::pair<std::string, std::function<void(Rows&)>>{"arm (statespace)", arm_rows},
        {"joint (statespace)", joint_rows}}) {
    Rows rows(group);
    try {
      produce(rows);
    } catch (const std::exception& e) {
      rows.note_only("(computation)", "-", "-", Status::kFailed, "", e.what());
    }
    auto part = rows.take();
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

}  // namespace delaylmi::reproduce
