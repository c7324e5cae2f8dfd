// Every published number of the table-tennis arm and the DC-motor joint (docs/statespace.md
// §3, §4), recomputed from the data in problems/arm_joint and compared to the digits
// printed (a value matches when it rounds to the printed text), with the g each one needs.
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <analysis/statespace/dc_motor_joint.hpp>
#include <analysis/statespace/discretization.hpp>
#include <analysis/statespace/error.hpp>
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

namespace ss = delaylmi::analysis::statespace;
namespace aj = delaylmi::problems::arm_joint;
using Complex = std::complex<double>;

namespace {

void expect_printed(const aj::PrintedNumber& p, double computed, const std::string& what) {
  EXPECT_TRUE(p.matches(computed)) << what << ": published " << p.text << ", computed " << computed
                                   << " (allowed ±" << p.half_unit << ")";
}

void expect_printed_list(const std::vector<aj::PrintedNumber>& published,
                         const Eigen::VectorXd& computed,
                         const std::string& what) {
  ASSERT_EQ(static_cast<Eigen::Index>(published.size()), computed.size()) << what;
  for (std::size_t i = 0; i < published.size(); ++i) {
    expect_printed(published[i],
                   computed(static_cast<Eigen::Index>(i)),
                   what + "[" + std::to_string(i + 1) + "]");
  }
}

// Each published pole (Im ≥ 0) against the nearest computed pole with Im ≥ 0.
std::vector<Complex> expect_poles(const std::vector<aj::PrintedComplex>& published,
                                  const std::vector<Complex>& computed,
                                  const std::string& what) {
  std::vector<Complex> matched;
  for (std::size_t i = 0; i < published.size(); ++i) {
    const auto best =
        ss::nearest_upper_pole(computed, Complex(published[i].re.value, published[i].im.value));
    if (!best) {
      ADD_FAILURE() << what << ": no computed pole with Im >= 0";
      return matched;
    }
    matched.push_back(*best);
    const std::string label = what + "[" + std::to_string(i + 1) + "]";
    expect_printed(published[i].re, best->real(), label + ".re");
    expect_printed(published[i].im, best->imag(), label + ".im");
  }
  return matched;
}

Eigen::VectorXd row(const Eigen::MatrixXd& M) {
  return Eigen::Map<const Eigen::VectorXd>(M.data(), M.size());
}

class ArmReproduceTest : public testing::Test {
 protected:
  aj::ArmDataSet data = aj::default_arm_data();
  ss::StateSpace code = aj::arm_force_model(data.with_g(data.g_code));      // g = 9.81
  ss::StateSpace design = aj::arm_force_model(data.with_g(data.g_design));  // g = 9.8
};

}  // namespace

TEST_F(ArmReproduceTest, ReferenceModelMatrices) {
  // A and B of the model of docs/statespace.md §3 (g = 9.81), against an independent
  // recomputation to 7 significant digits.
  EXPECT_NEAR(code.A(1, 2), 4.960112, 5e-7);
  EXPECT_NEAR(code.A(3, 2), -33.72876, 5e-6);
  EXPECT_NEAR(code.A(5, 4), -35.05146, 5e-6);
  EXPECT_NEAR(code.A(3, 5), -3.208989e-04, 5e-11);
  const ss::StateSpace full = aj::arm_model(data.parameters);
  EXPECT_NEAR(full.B(1, 0), 28.0 / 178, 1e-15);
  EXPECT_NEAR(full.B(1, 1), -60.0 / 178, 1e-15);
  EXPECT_NEAR(full.B(1, 2), 36.0 / 178, 1e-15);
  EXPECT_NEAR(full.B(5, 2), 7.2808989, 5e-8);
}

TEST_F(ArmReproduceTest, OpenLoopPolesDampingAndTimeConstants) {
  const auto poles = ss::eigenvalues(code.A);
  for (const auto* set : {&data.published, &data.spec}) {
    const auto matched = expect_poles(set->complex_at("open_loop_poles"), poles, "open-loop pole");
    const auto& zeta = set->at("open_loop_damping");
    const auto& tau = set->at("open_loop_time_constant");
    ASSERT_EQ(zeta.size(), matched.size());
    for (std::size_t i = 0; i < matched.size(); ++i) {
      const ss::PoleInfo info = ss::pole_info(matched[i]);
      expect_printed(zeta[i], info.damping, "damping " + std::to_string(i + 1));
      expect_printed(tau[i], info.time_constant, "time constant " + std::to_string(i + 1));
    }
  }
}

TEST_F(ArmReproduceTest, TransferFunctionsAndZeros) {
  const ss::StateSpace full = aj::arm_model(data.parameters);
  const char* inputs[] = {"F", "T1", "T2"};
  const std::pair<const char*, Eigen::Index> outputs[] = {{"x", 0}, {"theta1", 2}, {"theta2", 4}};
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (const auto& [name, state] : outputs) {
      ss::StateSpace s = full;
      s.C = Eigen::MatrixXd::Zero(1, 6);
      s.C(0, state) = 1;
      const ss::TransferFunction tf = ss::transfer_function(s, i, 0);
      const std::string key = std::string("num_") + inputs[i] + "_" + name;
      SCOPED_TRACE(key);
      expect_printed_list(data.published.at("denominator"), tf.denominator, "den");
      EXPECT_EQ(tf.numerator(0), 0.0);
      EXPECT_EQ(tf.numerator(1), 0.0);
      const auto& num = data.published.at(key);
      ASSERT_EQ(num.size(), 5U);
      for (std::size_t k = 0; k < 5; ++k) {
        const double c = tf.numerator(static_cast<Eigen::Index>(k) + 2);
        if (num[k].text == "0") {
          EXPECT_EQ(c, 0.0) << key << " s^" << 4 - k << " should be exactly zero";
        } else {
          expect_printed(num[k], c, key + " s^" + std::to_string(4 - k));
        }
      }
      if (i == 0 && state == 0) {
        const auto zeros = ss::transfer_zeros(tf);
        EXPECT_EQ(zeros.size(), 4U);
        expect_poles(data.published.complex_at("zeros_F_x"), zeros, "zero of G_Fx");
      }
    }
  }
}

TEST_F(ArmReproduceTest, RouthArray) {
  // The report's table comes from the 4-digit rounded den(s)/s.
  const auto& den = data.published.at("denominator");
  Eigen::VectorXd rounded(6);
  for (Eigen::Index k = 0; k < 6; ++k) rounded(k) = den[static_cast<std::size_t>(k)].value;
  const Eigen::MatrixXd R = ss::routh_array(rounded);
  Eigen::VectorXd entries(6);
  entries << R(2, 0), R(2, 1), R(3, 0), R(3, 1), R(4, 0), R(5, 0);
  expect_printed_list(data.published.at("routh_rounded"), entries, "Routh (rounded)");
  const Eigen::VectorXd exact = ss::characteristic_polynomial(code.A).head(6);
  const Eigen::VectorXd col = ss::routh_first_column(exact);
  expect_printed_list(data.spec.at("routh_exact"), col.segment(2, 3), "Routh (exact)");
}

TEST_F(ArmReproduceTest, ControllabilityAndObservability) {
  const ss::RankReport c = ss::numerical_rank(ss::controllability_matrix(code.A, code.B));
  const ss::RankReport o = ss::numerical_rank(ss::observability_matrix(code.A, code.C));
  expect_printed(data.published.at("ctrb_rank")[0], static_cast<double>(c.rank), "rank ctrb");
  expect_printed(data.published.at("obsv_rank")[0], static_cast<double>(o.rank), "rank obsv");
  expect_printed(data.spec.at("ctrb_condition")[0], c.condition_number, "cond ctrb");
  expect_printed(data.spec.at("obsv_condition")[0], o.condition_number, "cond obsv");
}

TEST_F(ArmReproduceTest, PolePlacementGainBothValuesOfG) {
  const ss::PlacementResult k98 = ss::place(design.A, design.B, data.place_poles);
  expect_printed_list(data.published.at("K_place"), row(k98.K), "K_ap (g = 9.8)");
  const ss::PlacementResult k981 = ss::place(code.A, code.B, data.place_poles);
  expect_printed_list(data.spec.at("K_place"), row(k981.K), "K_ap (g = 9.81)");
  EXPECT_LE(k98.max_pole_error, 1e-10);
}

TEST_F(ArmReproduceTest, LqrGainAndPolesBothValuesOfG) {
  const Eigen::MatrixXd Q = data.lqr_Q_scale * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd R = data.lqr_R * Eigen::MatrixXd::Identity(1, 1);
  const ss::LqrResult l98 = ss::lqr(design.A, design.B, Q, R);
  expect_printed_list(data.published.at("K_lqr"), row(l98.K), "K_LQ (g = 9.8)");
  expect_poles(data.published.complex_at("lqr_poles"), l98.closed_loop, "LQ pole (g = 9.8)");
  const ss::LqrResult l981 = ss::lqr(code.A, code.B, Q, R);
  expect_printed_list(data.spec.at("K_lqr"), row(l981.K), "K_LQ (g = 9.81)");
  expect_poles(data.spec.complex_at("lqr_poles"), l981.closed_loop, "LQ pole (g = 9.81)");
  EXPECT_LE(l98.riccati_residual_rel, 1e-12);
}

TEST_F(ArmReproduceTest, ObserverGains) {
  const ss::ObserverResult ob2c = ss::place_observer(code.A, code.C, data.observer_ob2_code_poles);
  expect_printed_list(data.spec.at("L_ob2_code"), row(ob2c.L), "OB2 (code)");
  const ss::ObserverResult ob2t = ss::place_observer(code.A, code.C, data.observer_ob2_text_poles);
  expect_printed_list(data.spec.at("L_ob2_text"), row(ob2t.L), "OB2 (text)");
  const ss::ObserverResult lq =
      ss::lq_observer(code.A,
                      code.C,
                      data.observer_lq_Q_scale * Eigen::MatrixXd::Identity(6, 6),
                      data.observer_lq_R * Eigen::MatrixXd::Identity(1, 1));
  expect_printed_list(data.spec.at("L_lq"), row(lq.L), "Ko_lq");
  expect_poles(data.spec.complex_at("L_lq_poles"), lq.error_poles, "eig(A - Ko_lq C)");
}

TEST_F(ArmReproduceTest, IllConditionedObserverOb1) {
  // Gains up to 1.6e7 (docs/statespace.md §3): a relative error of about 1e-6 is allowed. The
  // Hessenberg form of the placement stays within 1e-7 of the exact rational reference.
  const ss::ObserverResult ob1 = ss::place_observer(code.A, code.C, data.observer_ob1_poles);
  const auto& ref = data.spec.at("L_ob1");
  ASSERT_EQ(ref.size(), 6U);
  for (std::size_t i = 0; i < 6; ++i) {
    const double got = ob1.L(static_cast<Eigen::Index>(i), 0);
    EXPECT_LE(std::abs(got - ref[i].value), 1e-7 * std::abs(ref[i].value) + ref[i].half_unit)
        << "L_ob1[" << i + 1 << "] published " << ref[i].text << ", computed " << got;
  }
  const Eigen::VectorXd want = ss::poly_from_roots(data.observer_ob1_poles);
  const Eigen::VectorXd got = ss::characteristic_polynomial(code.A - ob1.L * code.C);
  EXPECT_LE((got - want).cwiseQuotient(want).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(JointReproduceTest, MotorAndTransferFunctions) {
  const aj::JointDataSet d = aj::default_joint_data();
  const auto& p = d.published;
  expect_printed(p.at("motor_gain")[0], d.joint.motor_gain(), "K");
  expect_printed(p.at("time_constant")[0], d.joint.time_constant(), "Tm");
  const ss::StateSpace m = ss::joint_model(d.joint);
  const ss::TransferFunction gp = ss::transfer_function(m, 0, 0);
  expect_printed_list(p.at("Gp_denominator"), gp.denominator, "Gp den");
  EXPECT_EQ(gp.numerator(0), 0.0);
  EXPECT_EQ(gp.numerator(1), 0.0);
  expect_printed(p.at("Gp_numerator")[0], gp.numerator(2), "Gp num");
  const ss::StepMetrics gv =
      ss::step_metrics(ss::joint_velocity_model(d.joint), 0, 0, d.step_t_final);
  expect_printed(p.at("Gv_final_value")[0], gv.final_value, "Gv final value");
  expect_printed(p.at("Gv_tau")[0], d.joint.time_constant(), "Gv tau");
  ASSERT_TRUE(gv.rise_time && gv.settling_time_2 && gv.settling_time_5);
  expect_printed(p.at("Gv_rise_time")[0], *gv.rise_time, "Gv rise");
  expect_printed(p.at("Gv_settling_2")[0], *gv.settling_time_2, "Gv ts2");
  expect_printed(p.at("Gv_settling_5")[0], *gv.settling_time_5, "Gv ts5");
  EXPECT_EQ(gv.overshoot_percent, 0.0);
  EXPECT_FALSE(gv.peak_time.has_value());
}

TEST(JointReproduceTest, PdDesignTable) {
  const aj::JointDataSet d = aj::default_joint_data();
  const auto& p = d.published;
  for (std::size_t i = 0; i < d.pd_omega_n.size(); ++i) {
    const double wn = d.pd_omega_n[i];
    SCOPED_TRACE(testing::Message() << "omega_n " << wn);
    // The table explores ωn beyond ωr/2 = 30 too, so the bound is not imposed here.
    const ss::PdDesign pd = ss::pd_critical_damping(d.joint, wn);
    expect_printed(p.at("pd_Kp")[i], pd.Kp, "Kp");
    expect_printed(p.at("pd_Kd")[i], pd.Kd, "Kd");
    const ss::StepMetrics e = ss::step_metrics(pd.on_error, 0, 0, d.step_t_final);
    const ss::StepMetrics o = ss::step_metrics(pd.on_output, 0, 0, d.step_t_final);
    ASSERT_TRUE(e.peak_time && e.rise_time && e.settling_time_2 && e.settling_time_5);
    ASSERT_TRUE(o.rise_time && o.settling_time_2 && o.settling_time_5);
    expect_printed(p.at("pd_overshoot")[i], e.overshoot_percent, "Mp");
    expect_printed(p.at("pd_peak_time")[i], *e.peak_time, "tp");
    expect_printed(p.at("pd_rise_time")[i], *e.rise_time, "tr");
    expect_printed(p.at("pd_settling_2")[i], *e.settling_time_2, "ts2");
    expect_printed(p.at("pd_settling_5")[i], *e.settling_time_5, "ts5");
    expect_printed(p.at("pd_output_rise_time")[i], *o.rise_time, "tr (D on output)");
    expect_printed(p.at("pd_output_settling_2")[i], *o.settling_time_2, "ts2 (D on output)");
    expect_printed(p.at("pd_output_settling_5")[i], *o.settling_time_5, "ts5 (D on output)");
    EXPECT_EQ(o.overshoot_percent, 0.0);  // critically damped without the zero
    // Closed form y = 1 − e^{−ωn t}(1 + (ωn − a)t), a = KT Kd / (Ra Je), at t = tp.
    const double a = d.joint.KT * pd.Kd / (d.joint.Ra * d.joint.Je);
    const double t = *e.peak_time;
    EXPECT_NEAR(1 + e.overshoot_percent / 100, 1 - std::exp(-wn * t) * (1 + (wn - a) * t), 1e-10);
  }
  const ss::PdDesign pd30 = ss::pd_critical_damping(d.joint, 30.0, d.pd_omega_r);
  expect_printed(p.at("pd_min_omega_n")[0], pd30.min_omega_n, "Kd > 0 bound");
  expect_printed(p.at("pd_zero")[0], pd30.zero, "PD zero");
  const ss::TransferFunction t = ss::transfer_function(pd30.on_error, 0, 0);
  expect_printed(p.at("pd_T_numerator")[0], t.numerator(1), "T(s) s^1");
  expect_printed(p.at("pd_T_numerator")[1], t.numerator(2), "T(s) s^0");
  EXPECT_THROW(ss::pd_critical_damping(d.joint, 31.0, d.pd_omega_r), ss::StateSpaceError);
  EXPECT_THROW(ss::pd_critical_damping(d.joint, 3.0), ss::StateSpaceError);
}

TEST(JointReproduceTest, ComputedTorqueWithWrongMasses) {
  const aj::JointDataSet d = aj::default_joint_data();
  const ss::PlanarArm plant{
      d.ct_masses[0], d.ct_masses[1], d.ct_lengths[0], d.ct_lengths[1], d.ct_g};
  ss::PlanarArm model = plant;
  model.m1 *= d.ct_model_mass_factor;
  model.m2 *= d.ct_model_mass_factor;
  const ss::Reference ref{[](double t) { return Eigen::Vector2d(std::sin(t), std::cos(t)); },
                          [](double t) { return Eigen::Vector2d(std::cos(t), -std::sin(t)); },
                          [](double t) { return Eigen::Vector2d(-std::sin(t), -std::cos(t)); }};
  const Eigen::Matrix2d Kp = d.ct_Kp * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d Kd = d.ct_Kd * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d e0(d.ct_e0[0], d.ct_e0[1]), ed0(d.ct_edot0[0], d.ct_edot0[1]);
  // RK4 with h = 1e-3 is converged far below the 4 printed digits.
  const ss::ComputedTorqueRun run =
      ss::simulate_computed_torque(plant, model, Kp, Kd, ref, e0, ed0, d.ct_t_final, 1e-3);
  expect_printed_list(d.published.at("ct_error"), run.error, "e(5)");
  // The exact model drives the error to zero.
  const ss::ComputedTorqueRun exact =
      ss::simulate_computed_torque(plant, plant, Kp, Kd, ref, e0, ed0, d.ct_t_final, 1e-3);
  EXPECT_LE(exact.error.norm(), 1e-6);
}

TEST(JointReproduceTest, RlsAndOneStepAhead) {
  const aj::JointDataSet d = aj::default_joint_data();
  const ss::StateSpace m = ss::joint_model(d.joint);
  const ss::Discretization z = ss::zoh(m.A, m.B, d.rls_sample_time);
  const Eigen::Matrix2d F = z.Phi;
  Eigen::VectorXd Fv(4);
  Fv << F(0, 0), F(0, 1), F(1, 0), F(1, 1);
  expect_printed_list(d.published.at("rls_F"), Fv, "F");
  expect_printed_list(d.published.at("rls_G"), z.Gamma.col(0), "G");
  Eigen::MatrixXd truth(3, 2);
  truth.topRows(2) = z.Phi.transpose();
  truth.row(2) = z.Gamma.transpose();
  Eigen::MatrixXd Phi(d.rls_steps, 3), Y(d.rls_steps, 2);
  for (std::size_t r = 0; r < d.rls_rho.size(); ++r) {
    ss::RecursiveLeastSquares rls(3, 2, d.rls_rho[r], d.rls_p0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    for (int k = 0; k < d.rls_steps; ++k) {
      const double u = std::sin(0.05 * k) + 0.5 * std::sin(0.31 * k) + 0.25 * std::sin(1.7 * k);
      Eigen::VectorXd phi(3);
      phi << x, u;
      const Eigen::VectorXd next = z.Phi * x + z.Gamma * u;
      rls.update(phi, next);
      Phi.row(k) = phi.transpose();
      Y.row(k) = next.transpose();
      x = next;
    }
    expect_printed(d.published.at("rls_max_error")[r],
                   (rls.theta() - truth).cwiseAbs().maxCoeff(),
                   "RLS max parameter error, rho " + std::to_string(d.rls_rho[r]));
  }
  // Batch LS recovers F and G to 1e-15 in the reference computation; allow 1e-13 for another QR.
  EXPECT_LE((ss::batch_least_squares(Phi, Y) - truth).cwiseAbs().maxCoeff(), 1e-13);
  const Eigen::MatrixXd Q = Eigen::Vector2d(d.osa_Q[0], d.osa_Q[1]).asDiagonal();
  const Eigen::MatrixXd R = d.osa_R * Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd K1 = ss::one_step_ahead_gain(z.Phi, z.Gamma, Q, R);
  expect_printed_list(d.published.at("osa_K"), K1.row(0).transpose(), "K1");
  const auto poles = ss::eigenvalues(z.Phi - z.Gamma * K1);
  Eigen::VectorXd re(2);
  re << poles[0].real(), poles[1].real();
  EXPECT_EQ(poles[0].imag(), 0.0);
  expect_printed_list(d.published.at("osa_poles"), re, "eig(F - G K1)");
}
