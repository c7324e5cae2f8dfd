// problems/teleoperation: the n-link arm model (mass matrix, Coriolis, gravity, kinematics),
// the inertia bounds of docs/teleoperation.md §1, the data file and its validation, and the
// nonlinear closed-loop simulation of docs/teleoperation.md §5.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <problems/teleoperation/arm.hpp>
#include <problems/teleoperation/simulation.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>

namespace tp = delaylmi::problems::teleoperation;
using testing::HasSubstr;

namespace {

constexpr double kEps = 2.220446049250313e-16;

std::filesystem::path data_file() {
  return std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." / "problems" /
         "teleoperation" / "data" / "paper.toml";
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::VectorXd random_vector(std::mt19937_64& rng, Eigen::Index n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

tp::PlanarArm three_link() {
  return tp::PlanarArm{Eigen::Vector3d(1.5, 0.8, 0.4), Eigen::Vector3d(0.4, 0.3, 0.25)};
}

// The paper file with one line replaced (`from` must occur once).
std::string paper_with(const std::string& from, const std::string& to) {
  std::string text(tp::embedded_paper_toml());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    (void)tp::parse_teleoperation(text, "test.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// ---- the model ---------------------------------------------------------------------------

TEST(TeleoperationArmTest, TwoLinkMassMatrixIsThePrintedFormula) {
  const tp::PlanarArm arm = tp::make_2r_arm(3.9473, 0.6232, 0.38, 0.38);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 2, std::numbers::pi);
    const Eigen::MatrixXd M = tp::mass_matrix(arm, q);
    const Eigen::Matrix2d M2 = tp::mass_matrix_2r(3.9473, 0.6232, 0.38, 0.38, q(1));
    EXPECT_LE((M - M2).norm(), 16 * kEps * M2.norm()) << "q = " << q.transpose();
  }
}

TEST(TeleoperationArmTest, TwoLinkCoriolisIsSpong) {
  // docs/teleoperation.md §5: C q̇ = [−β(2q̇1q̇2 + q̇2²), βq̇1²], β = m2 l1 l2 sin q2.
  const double m2 = 0.3185, l1 = 0.38, l2 = 0.38;
  const tp::PlanarArm arm = tp::make_2r_arm(3.2409, m2, l1, l2);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 2, std::numbers::pi);
    const Eigen::VectorXd dq = random_vector(rng, 2, 3.0);
    const double beta = m2 * l1 * l2 * std::sin(q(1));
    const Eigen::Vector2d expected(-beta * (2 * dq(0) * dq(1) + dq(1) * dq(1)),
                                   beta * dq(0) * dq(0));
    const Eigen::VectorXd got = tp::coriolis_matrix(arm, q, dq) * dq;
    EXPECT_LE((got - expected).norm(), 64 * kEps * (1 + expected.norm()));
  }
}

TEST(TeleoperationArmTest, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937_64 rng(3);
  for (const tp::PlanarArm& arm : {tp::make_2r_arm(3.9473, 0.6232, 0.38, 0.38), three_link()}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, arm.dof(), std::numbers::pi);
      const Eigen::MatrixXd M = tp::mass_matrix(arm, q);
      EXPECT_LE((M - M.transpose()).norm(), 4 * kEps * M.norm());
      const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly)
                              .eigenvalues()(0);
      EXPECT_GT(lmin, 0);
    }
  }
}

TEST(TeleoperationArmTest, ChristoffelPropertyMdotMinusTwoCIsSkew) {
  // Ṁ = Σ_i ∂M/∂q_i q̇_i by central differences along q̇ (step 1e-6: error ~1e-12·‖M''‖).
  std::mt19937_64 rng(5);
  for (const tp::PlanarArm& arm : {tp::make_2r_arm(3.9473, 0.6232, 0.38, 0.38), three_link()}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, arm.dof(), std::numbers::pi);
      const Eigen::VectorXd dq = random_vector(rng, arm.dof(), 2.0);
      const double s = 1e-6;
      const Eigen::MatrixXd Mdot =
          (tp::mass_matrix(arm, q + s * dq) - tp::mass_matrix(arm, q - s * dq)) / (2 * s);
      const Eigen::MatrixXd N = Mdot - 2 * tp::coriolis_matrix(arm, q, dq);
      EXPECT_LE((N + N.transpose()).norm(), 1e-8 * (1 + Mdot.norm()));
      // The analytic ∂M/∂q agrees with the differences too.
      Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(arm.dof(), arm.dof());
      const auto dM = tp::mass_matrix_derivatives(arm, q);
      for (Eigen::Index i = 0; i < arm.dof(); ++i)
        analytic += dM[static_cast<std::size_t>(i)] * dq(i);
      EXPECT_LE((analytic - Mdot).norm(), 1e-8 * (1 + Mdot.norm()));
    }
  }
}

TEST(TeleoperationArmTest, GravityAndJacobianAreDerivatives) {
  std::mt19937_64 rng(9);
  const tp::PlanarArm arm = three_link();
  const double s = 1e-6;  // central differences: error ~1e-12
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 3, std::numbers::pi);
    const Eigen::VectorXd g = tp::gravity_torque(arm, q, 9.81);
    const Eigen::MatrixXd J = tp::jacobian(arm, q);
    for (Eigen::Index i = 0; i < 3; ++i) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
      e(i) = s;
      EXPECT_NEAR(
          (tp::potential_energy(arm, q + e, 9.81) - tp::potential_energy(arm, q - e, 9.81)) /
              (2 * s),
          g(i),
          1e-8);
      const Eigen::Vector2d dp =
          (tp::tip_position(arm, q + e) - tp::tip_position(arm, q - e)) / (2 * s);
      EXPECT_LE((dp - J.col(i)).norm(), 1e-8);
    }
  }
  // Stretched along +X the tip is at Σ l; straight up, gravity has no torque.
  EXPECT_NEAR(tp::tip_position(arm, Eigen::Vector3d::Zero()).x(), 0.95, 4 * kEps);
  EXPECT_LE(tp::gravity_torque(arm, Eigen::Vector3d(std::numbers::pi / 2, 0, 0), 9.81).norm(),
            1e-14);
}

TEST(TeleoperationArmTest, UnforcedUndampedArmConservesEnergy) {
  // RK4, h = 1e-3 s over 3 s: the local error is O(h⁵), the drift ~1e-9 relative here.
  for (const tp::PlanarArm& arm : {tp::make_2r_arm(3.9473, 0.6232, 0.38, 0.38), three_link()}) {
    const Eigen::Index n = arm.dof();
    const double g0 = 9.81, h = 1e-3;
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.3, 1.1),
                    dq = Eigen::VectorXd::Constant(n, 0.5);
    const auto energy = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      return 0.5 * vv.dot(tp::mass_matrix(arm, qq) * vv) + tp::potential_energy(arm, qq, g0);
    };
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const auto acc = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      return tp::forward_dynamics(arm, qq, vv, zero, g0);
    };
    const double E0 = energy(q, dq);
    double scale = std::abs(E0);
    for (int k = 0; k < 3000; ++k) {
      const Eigen::VectorXd a1 = acc(q, dq);
      const Eigen::VectorXd q2 = q + h / 2 * dq, v2 = dq + h / 2 * a1;
      const Eigen::VectorXd a2 = acc(q2, v2);
      const Eigen::VectorXd q3 = q + h / 2 * v2, v3 = dq + h / 2 * a2;
      const Eigen::VectorXd a3 = acc(q3, v3);
      const Eigen::VectorXd q4 = q + h * v3, v4 = dq + h * a3;
      const Eigen::VectorXd a4 = acc(q4, v4);
      q += h / 6 * (dq + 2 * v2 + 2 * v3 + v4);
      dq += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      scale = std::max(scale, 0.5 * dq.dot(tp::mass_matrix(arm, q) * dq));
    }
    EXPECT_LE(std::abs(energy(q, dq) - E0), 1e-7 * scale) << "n = " << n;
  }
}

// ---- inertia bounds (docs/teleoperation.md §1, printed to 10 digits) ---------------------

TEST(TeleoperationInertiaTest, PaperBoundsReproduceThePrintedValues) {
  const tp::TeleoperationProblem p = tp::paper_teleoperation();
  const tp::InertiaBounds m = tp::inertia_bounds(p.master);
  const tp::InertiaBounds s = tp::inertia_bounds(p.slave);
  EXPECT_NEAR(m.rho1, 0.0530499063, 1e-9);
  EXPECT_NEAR(m.rho2, 0.9668906137, 1e-9);
  EXPECT_NEAR(s.rho1, 0.0323364150, 1e-9);
  EXPECT_NEAR(s.rho2, 0.6656065450, 1e-9);
  // Both extremes at q2 = 0 (docs/teleoperation.md §1), where the closed form is exact.
  for (const auto* b : {&m, &s}) {
    EXPECT_NEAR(std::remainder(b->q_min(1), 2 * std::numbers::pi), 0, 1e-6);
    EXPECT_NEAR(std::remainder(b->q_max(1), 2 * std::numbers::pi), 0, 1e-6);
    EXPECT_LE(b->rho1, b->grid_rho1);
    EXPECT_GE(b->rho2, b->grid_rho2);
  }
  const Eigen::Matrix2d M0 = tp::mass_matrix_2r(3.9473, 0.6232, 0.38, 0.38, 0);
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M0).eigenvalues();
  EXPECT_NEAR(m.rho1, ev(0), 16 * kEps);
  EXPECT_NEAR(m.rho2, ev(1), 16 * kEps);
}

TEST(TeleoperationInertiaTest, BoundsHoldOnRandomConfigurations) {
  const tp::PlanarArm arm = three_link();
  tp::InertiaBoundsSettings settings;
  settings.grid_points_total =
      4000;  // a coarse grid keeps the test short; refinement does the rest
  const tp::InertiaBounds b = tp::inertia_bounds(arm, settings);
  ASSERT_GT(b.rho1, 0);
  ASSERT_GT(b.rho2, b.rho1);
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 3, std::numbers::pi);
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                                   tp::mass_matrix(arm, q), Eigen::EigenvaluesOnly)
                                   .eigenvalues();
    EXPECT_GE(ev(0), b.rho1 - 1e-12);
    EXPECT_LE(ev(2), b.rho2 + 1e-12);
  }
  // The largest eigenvalue peaks with the arm stretched (q2 = q3 = 0).
  const Eigen::VectorXd ev0 =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(tp::mass_matrix(arm, Eigen::Vector3d::Zero()),
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues();
  EXPECT_NEAR(b.rho2, ev0(2), 1e-10);
}

// ---- the data file -----------------------------------------------------------------------

TEST(TeleoperationDataTest, BuiltInCopyEqualsTheFile) {
  EXPECT_EQ(std::string(tp::embedded_paper_toml()), read(data_file()))
      << "problems/teleoperation/src/embedded_data.cpp is out of date";
  EXPECT_TRUE(std::filesystem::exists(tp::paper_data_file()));
}

TEST(TeleoperationDataTest, PaperCaseHoldsThePaperValues) {
  const tp::TeleoperationProblem p = tp::load_teleoperation(data_file());
  ASSERT_EQ(p.dof(), 2);
  EXPECT_EQ(p.master.masses, Eigen::Vector2d(3.9473, 0.6232));
  EXPECT_EQ(p.slave.masses, Eigen::Vector2d(3.2409, 0.3185));
  EXPECT_EQ(p.master.lengths, Eigen::Vector2d(0.38, 0.38));
  EXPECT_EQ(p.alpha_m, 3.0 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(p.alpha_s, 3.0 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(p.K_m, 0.3 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(p.K_s, 0.3 * Eigen::Matrix2d::Identity());
  EXPECT_EQ(p.saturation, Eigen::Vector2d(3, 3));
  EXPECT_EQ(p.mu1, 0.01);
  EXPECT_EQ(p.mu2, 0.99);
  EXPECT_EQ(p.convention, tp::DelayConvention::kTotal);
  EXPECT_EQ(p.simulation.step_seconds, 2e-4);
  EXPECT_EQ(p.simulation.delay_max_seconds, 1.469);
  EXPECT_EQ(p.simulation.wall_stiffness, 20000);
  EXPECT_NEAR((p.simulation.qm0 - p.simulation.qs0).norm(), 0.88, 1e-15);
  // A file without [simulation] gets the same defaults.
  const std::string text(tp::embedded_paper_toml());
  const tp::TeleoperationProblem q =
      tp::parse_teleoperation(text.substr(0, text.find("[simulation]")), "no-sim.toml");
  EXPECT_EQ(q.simulation.qm0, p.simulation.qm0);
  EXPECT_EQ(q.simulation.qs0, p.simulation.qs0);
  EXPECT_EQ(q.simulation.human_force, p.simulation.human_force);
  EXPECT_EQ(q.simulation.force_end_seconds, p.simulation.force_end_seconds);
  EXPECT_EQ(q.simulation.duration_seconds, p.simulation.duration_seconds);
}

TEST(TeleoperationDataTest, NLinkArraysAndMatrixGainsLoad) {
  const std::string text = R"(
[master]
masses = [1.5, 0.8, 0.4]
lengths = [0.4, 0.3, 0.25]
[slave]
masses = [1.0, 0.5, 0.3]
lengths = [0.4, 0.3, 0.25]
[controller]
alpha_m = [[3, 0.1, 0], [0.1, 3, 0], [0, 0, 2]]
alpha_s = 3
K_m = 0.3
K_s = [[0.3, 0, 0], [0, 0.3, 0], [0, 0, 0.2]]
saturation = [3, 3, 2]
[delay]
mu = [0.0, 0.5]
convention = "per-channel"
[simulation]
duration = 0.5
qm0 = [0.1, 0.2, 0.3]
qs0 = [0, 0, 0]
)";
  const tp::TeleoperationProblem p = tp::parse_teleoperation(text, "three.toml");
  EXPECT_EQ(p.dof(), 3);
  EXPECT_EQ(p.alpha_m(0, 1), 0.1);
  EXPECT_EQ(p.K_s(2, 2), 0.2);
  EXPECT_EQ(p.saturation(2), 2);
  EXPECT_EQ(p.convention, tp::DelayConvention::kPerChannel);
  EXPECT_EQ(p.simulation.dqm0, Eigen::Vector3d::Zero());
  const tp::SimulationResult r = tp::simulate(p);  // a 3-link closed loop builds and runs
  EXPECT_EQ(r.series.size(), 51U);
  EXPECT_TRUE(r.series.qm.back().allFinite());
}

TEST(TeleoperationDataTest, BadInputNamesTheKey) {
  EXPECT_THAT(error_of(paper_with("m2 = 0.6232  # kg", "m2 = 0.6232\nm3 = 1.0")),
              HasSubstr("master.m3"));
  EXPECT_THAT(error_of(paper_with("[delay]", "[delays]\nx = 1\n[delay]")), HasSubstr("delays"));
  EXPECT_THAT(error_of(paper_with("m1 = 3.2409", "m1 = -3.2409")), HasSubstr("slave.masses"));
  EXPECT_THAT(error_of(paper_with("m1 = 3.2409", "m1 = -3.2409")), HasSubstr("m1"));
  EXPECT_THAT(error_of(paper_with("l2 = 0.38    # m", "l2 = 0.0")), HasSubstr("master.lengths"));
  EXPECT_THAT(error_of(paper_with("mu = [0.01, 0.99]", "mu = [0.99, 0.01]")),
              HasSubstr("delay.mu"));
  EXPECT_THAT(error_of(paper_with("mu = [0.01, 0.99]", "mu = [0.01, nan]")), HasSubstr("delay.mu"));
  EXPECT_THAT(error_of(paper_with("K_m = 0.3 ", "K_m = [[0.3, 0.1], [0.0, 0.3]] ")),
              HasSubstr("controller.K_m"));
  EXPECT_THAT(error_of(paper_with("K_m = 0.3 ", "K_m = [[0.3, 0.1], [0.0, 0.3]] ")),
              HasSubstr("symmetric"));
  EXPECT_THAT(error_of(paper_with("K_s = 0.3", "K_s = [[0.3, 0, 0], [0, 0.3, 0]]")),
              HasSubstr("controller.K_s"));
  EXPECT_THAT(error_of(paper_with("saturation = 3.0", "saturation = [3.0, 3.0, 3.0]")),
              HasSubstr("controller.saturation"));
  EXPECT_THAT(error_of(paper_with("alpha_s = 3.0", "alpha_s = -3.0")),
              HasSubstr("controller.alpha_s"));
  EXPECT_THAT(error_of(paper_with("Dmax = 1.469  ", "Dmax = -1.0  ")),
              HasSubstr("simulation.Dmax"));
  EXPECT_THAT(error_of(paper_with("convention = \"total\"", "convention = \"round-trip\"")),
              HasSubstr("delay.convention"));
  EXPECT_THAT(error_of(paper_with("qs0 = [0.0, 1.5707963267948966]", "qs0 = [0.0]")),
              HasSubstr("simulation.qs0"));
  EXPECT_THAT(error_of(paper_with("step = 2e-4", "step = nan")), HasSubstr("simulation.step"));
  EXPECT_THAT(error_of(paper_with("step = 2e-4", "stepp = 2e-4")), HasSubstr("simulation.stepp"));
  EXPECT_THAT(error_of("[master\n"), HasSubstr("test.toml:1"));
  EXPECT_THROW((void)tp::load_teleoperation("/nonexistent/teleop.toml"),
               tp::TeleoperationDataError);
  // Every error is an invalid_argument (the CLI maps it to exit code 2).
  try {
    (void)tp::parse_teleoperation(paper_with("m1 = 3.2409", "m1 = 0"), "x.toml");
    FAIL() << "no error";
  } catch (const std::invalid_argument&) {
  }
}

// ---- the simulation (docs/teleoperation.md §5) ------------------------------------------

TEST(TeleoperationSimulationTest, ChristoffelFormMatchesTheSimulatorsCoriolisVector) {
  // The simulator uses C q̇ = Σ m_i J_iᵀ J̇_i q̇; check it through a zero-delay, zero-gain run
  // against forward_dynamics over one RK4 step from a moving state.
  tp::TeleoperationProblem p = tp::paper_teleoperation();
  p.K_m = p.K_s = 1e-12 * Eigen::Matrix2d::Identity();
  p.alpha_m = p.alpha_s = 1e-12 * Eigen::Matrix2d::Identity();
  p.simulation.duration_seconds = 1e-3;
  p.simulation.step_seconds = 1e-3;
  p.simulation.sample_interval_seconds = 1e-3;
  p.simulation.human_force.setZero();
  p.simulation.dqm0 = Eigen::Vector2d(1.0, -2.0);
  p.simulation.dqs0 = Eigen::Vector2d(0.5, 1.5);
  const tp::SimulationResult r = tp::simulate(p);
  // Gravity is compensated, so the arms move as free (gravity-less) arms.
  const double h = 1e-3;
  const auto rk4 = [&](const tp::PlanarArm& arm,
                       const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v) -> Eigen::VectorXd {
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(2);
    const auto a = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      return tp::forward_dynamics(arm, qq, vv, z, 0.0);
    };
    const Eigen::VectorXd a1 = a(q, v);
    const Eigen::VectorXd q2 = q + h / 2 * v, v2 = v + h / 2 * a1;
    const Eigen::VectorXd a2 = a(q2, v2);
    const Eigen::VectorXd q3 = q + h / 2 * v2, v3 = v + h / 2 * a2;
    const Eigen::VectorXd a3 = a(q3, v3);
    const Eigen::VectorXd q4 = q + h * v3, v4 = v + h * a3;
    const Eigen::VectorXd a4 = a(q4, v4);
    return q + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
  };
  EXPECT_LE((r.series.qm.back() - rk4(p.master, p.simulation.qm0, p.simulation.dqm0)).norm(),
            1e-11);
  EXPECT_LE((r.series.qs.back() - rk4(p.slave, p.simulation.qs0, p.simulation.dqs0)).norm(), 1e-11);
}

TEST(TeleoperationSimulationTest, PaperScenarioSlaveHoldsTheWallAndErrorDecays) {
  // The whole reconstructed scenario of docs/teleoperation.md §5, once (40 s of simulated time;
  // data/paper.toml).
  const tp::TeleoperationProblem p = tp::paper_teleoperation();
  const tp::SimulationResult r = tp::simulate(p);
  const tp::TimeSeries& ts = r.series;
  ASSERT_EQ(ts.size(), 4001U);
  EXPECT_NEAR(*ts.error_norm_at(0), 0.88, 1e-12);
  ASSERT_TRUE(r.first_contact_seconds.has_value());
  const double contact = *r.first_contact_seconds;
  EXPECT_LT(contact, p.simulation.force_end_seconds);
  // During contact the slave stays at the wall within 1 mm (reference run: y = 0.5000, max
  // 0.50023).
  EXPECT_LE(r.max_slave_y, p.simulation.wall_y + 1e-3);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts.t[i] < contact + 1.0 || ts.t[i] > p.simulation.force_end_seconds) continue;
    EXPECT_NEAR(ts.tip_s[i].y(), p.simulation.wall_y, 1e-3) << "t = " << ts.t[i];
  }
  // After the force is released (25 s) the position error decreases.
  const double e25 = *ts.error_norm_at(25), e30 = *ts.error_norm_at(30);
  const double e35 = *ts.error_norm_at(35), e40 = *ts.error_norm_at(40);
  EXPECT_LT(e30, e25);
  EXPECT_LT(e35, e30);
  EXPECT_LT(e40, e35);
  // The delay is the sawtooth Dmax·(t mod 2)/2.
  EXPECT_NEAR(ts.delay[100], 1.469 * 1.0 / 2, 1e-12);  // t = 1 s
  // The CSV has a header and one row per sample.
  std::ostringstream csv;
  tp::write_csv(ts, csv);
  const std::string text = csv.str();
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), ts.size() + 1);
  EXPECT_THAT(text.substr(0, text.find('\n')), HasSubstr("t,delay,qm1,qm2,qs1,qs2"));
}

TEST(TeleoperationSimulationTest, InvalidSettingsThrowInvalidArgument) {
  tp::TeleoperationProblem p = tp::paper_teleoperation();
  p.simulation.step_seconds = 0;
  EXPECT_THROW((void)tp::simulate(p), tp::TeleoperationDataError);
}
