#include "problems/teleoperation/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <fmt/core.h>

namespace delaylmi::problems::teleoperation {
namespace {

// Everything the equations of motion need at one (q, q̇), in preallocated storage.
// For point masses the Lagrange equations are Σ_i m_i J_iᵀ(J_i q̈ + J̇_i q̇) + g = τ, so
// C(q, q̇) q̇ = Σ_i m_i J_iᵀ J̇_i q̇ with J̇_i q̇ = −Σ_{k≤i} l_k ω_k² (cos θ_k, sin θ_k),
// ω_k = q̇1 + … + q̇k (the Christoffel form of arm.hpp gives the same vector; tested).
class ArmEvaluator {
 public:
  ArmEvaluator(const PlanarArm& arm, double g0)
      : arm_(arm),
        g0_(g0),
        n_(arm.dof()),
        M(n_, n_),
        h(n_),
        g(n_),
        J(2, n_),
        llt_(n_),
        c_(n_),
        s_(n_),
        w2_(n_) {}

  // Fills M, h = C q̇ + g, g, J (tip) and tip.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& dq) {
    double theta = 0, omega = 0;
    for (Eigen::Index k = 0; k < n_; ++k) {
      theta += q(k);
      omega += dq(k);
      c_(k) = std::cos(theta);
      s_(k) = std::sin(theta);
      w2_(k) = omega * omega;
    }
    M.setZero();
    h.setZero();
    g.setZero();
    J.setZero();
    tip.setZero();
    Eigen::Vector2d bias = Eigen::Vector2d::Zero();
    for (Eigen::Index i = 0; i < n_; ++i) {
      const double l = arm_.lengths(i);
      tip += l * Eigen::Vector2d(c_(i), s_(i));
      bias -= l * w2_(i) * Eigen::Vector2d(c_(i), s_(i));
      // J_i: column j = Σ_{k=j}^{i} l_k (−sin θ_k, cos θ_k); built in J, then accumulated.
      Eigen::Vector2d col = Eigen::Vector2d::Zero();
      for (Eigen::Index j = i; j >= 0; --j) {
        col += arm_.lengths(j) * Eigen::Vector2d(-s_(j), c_(j));
        J.col(j) = col;
      }
      const double m = arm_.masses(i);
      M.noalias() += m * J.transpose() * J;
      h.noalias() += m * J.transpose() * bias;
      g.noalias() += (m * g0_) * J.row(1).transpose();
    }
    h += g;
  }

  // q̈ = M⁻¹(τ − h), after evaluate().
  void acceleration(const Eigen::VectorXd& tau, Eigen::Ref<Eigen::VectorXd> ddq) {
    llt_.compute(M);
    ddq = llt_.solve(tau - h);
  }

 private:
  const PlanarArm& arm_;
  double g0_;
  Eigen::Index n_;

 public:
  Eigen::MatrixXd M;
  Eigen::VectorXd h, g;
  Eigen::MatrixXd J;  // after evaluate(): the tip Jacobian (J_n)
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();

 private:
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd c_, s_, w2_;
};

// q at the step values t_k = k h, read back by linear interpolation.
class History {
 public:
  History(Eigen::Index n, long steps, double h) : n_(n), h_(h) {
    data_.reserve(static_cast<std::size_t>(n * (steps + 1)));
  }
  void push(const Eigen::Ref<const Eigen::VectorXd>& q) {
    data_.insert(data_.end(), q.data(), q.data() + n_);
  }
  // q(τ): q(0) for τ ≤ 0, the newest value beyond the newest step.
  void at(double tau, Eigen::Ref<Eigen::VectorXd> out) const {
    const long last = static_cast<long>(data_.size() / static_cast<std::size_t>(n_)) - 1;
    const double pos = tau / h_;
    if (!(pos > 0)) return copy(0, out);
    const auto k = static_cast<long>(std::floor(pos));
    if (k >= last) return copy(last, out);
    const double f = pos - static_cast<double>(k);
    for (Eigen::Index j = 0; j < n_; ++j) {
      out(j) = (1 - f) * value(k, j) + f * value(k + 1, j);
    }
  }

 private:
  double value(long k, Eigen::Index j) const { return data_[static_cast<std::size_t>(k * n_ + j)]; }
  void copy(long k, Eigen::Ref<Eigen::VectorXd> out) const {
    for (Eigen::Index j = 0; j < n_; ++j) out(j) = value(k, j);
  }
  Eigen::Index n_;
  double h_;
  std::vector<double> data_;
};

// sat(·): clips each component to ±S_j; returns whether any component was clipped.
bool saturate(Eigen::Ref<Eigen::VectorXd> u, const Eigen::VectorXd& S) {
  bool clipped = false;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (u(j) > S(j) || u(j) < -S(j)) {
      clipped = true;
      u(j) = std::clamp(u(j), -S(j), S(j));
    }
  }
  return clipped;
}

// The closed loop as ẋ = f(t, x), x = [qm, q̇m, qs, q̇s].
class ClosedLoop {
 public:
  explicit ClosedLoop(const TeleoperationProblem& p)
      : p_(p),
        s_(p.simulation),
        n_(p.dof()),
        master_(p.master, s_.gravity),
        slave_(p.slave, s_.gravity),
        delayed_(n_),
        u_(n_),
        tau_m(n_),
        tau_s(n_) {}

  double delay(double t) const {
    return s_.delay_max_seconds * std::fmod(t, s_.delay_period_seconds) / s_.delay_period_seconds;
  }
  Eigen::Vector2d human_force(double t) const {
    return t >= s_.force_start_seconds && t < s_.force_end_seconds ? s_.human_force
                                                                   : Eigen::Vector2d::Zero();
  }
  Eigen::Vector2d wall_force(double y) const {
    return y > s_.wall_y ? Eigen::Vector2d(0, -s_.wall_stiffness * (y - s_.wall_y))
                         : Eigen::Vector2d::Zero();
  }

  // ẋ at (t, x); the delayed positions are read from the histories.
  bool derivative(double t,
                  const Eigen::VectorXd& x,
                  const History& hist_m,
                  const History& hist_s,
                  Eigen::Ref<Eigen::VectorXd> dx) {
    const auto qm = x.segment(0, n_), dqm = x.segment(n_, n_);
    const auto qs = x.segment(2 * n_, n_), dqs = x.segment(3 * n_, n_);
    const double d = delay(t);
    master_.evaluate(qm, dqm);
    slave_.evaluate(qs, dqs);
    bool clipped = false;
    hist_s.at(t - d, delayed_);  // qs(t − ds)
    u_.noalias() = -p_.K_m * (qm - delayed_) - p_.alpha_m * dqm;
    clipped = saturate(u_, p_.saturation) || clipped;
    tau_m = u_ + master_.g;
    hist_m.at(t - d, delayed_);  // qm(t − dm)
    u_.noalias() = -p_.K_s * (qs - delayed_) - p_.alpha_s * dqs;
    clipped = saturate(u_, p_.saturation) || clipped;
    tau_s = u_ + slave_.g;
    f_h = human_force(t);
    f_w = wall_force(slave_.tip.y());
    tip_m = master_.tip;
    tip_s = slave_.tip;
    dx.segment(0, n_) = dqm;
    dx.segment(2 * n_, n_) = dqs;
    master_.acceleration(tau_m + master_.J.transpose() * f_h, dx.segment(n_, n_));
    slave_.acceleration(tau_s + slave_.J.transpose() * f_w, dx.segment(3 * n_, n_));
    return clipped;
  }

 private:
  const TeleoperationProblem& p_;
  const SimulationSettings& s_;
  Eigen::Index n_;
  ArmEvaluator master_, slave_;
  Eigen::VectorXd delayed_, u_;

 public:
  // Of the last derivative() call.
  Eigen::VectorXd tau_m, tau_s;
  Eigen::Vector2d f_h = Eigen::Vector2d::Zero(), f_w = Eigen::Vector2d::Zero();
  Eigen::Vector2d tip_m = Eigen::Vector2d::Zero(), tip_s = Eigen::Vector2d::Zero();
};

}  // namespace

std::optional<double> TimeSeries::error_norm_at(double time) const {
  if (t.empty() || !(time >= t.front() && time <= t.back())) return std::nullopt;
  const auto it = std::lower_bound(t.begin(), t.end(), time);
  const auto k = static_cast<std::size_t>(it - t.begin());
  const auto e = [&](std::size_t i) { return (qm[i] - qs[i]).norm(); };
  if (k == 0 || t[k] == time) return e(k);
  const double f = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - f) * e(k - 1) + f * e(k);
}

SimulationResult simulate(const TeleoperationProblem& problem) {
  problem.validate();
  const SimulationSettings& s = problem.simulation;
  const Eigen::Index n = problem.dof();
  s.require_initial_state(n);
  const double h = s.step_seconds;
  const auto steps = static_cast<long>(std::llround(s.duration_seconds / h));
  // (the ratio is capped: a sample interval beyond the duration stores the ends only)
  const long every = std::max(1L,
                              static_cast<long>(std::llround(std::min(
                                  s.sample_interval_seconds / h, static_cast<double>(steps) + 1))));

  ClosedLoop loop(problem);
  History hist_m(n, steps, h), hist_s(n, steps, h);
  Eigen::VectorXd x(4 * n), k1(4 * n), k2(4 * n), k3(4 * n), k4(4 * n), y(4 * n);
  x << s.qm0, s.dqm0, s.qs0, s.dqs0;
  hist_m.push(x.segment(0, n));
  hist_s.push(x.segment(2 * n, n));

  SimulationResult r;
  TimeSeries& ts = r.series;
  const auto record = [&](double t) {
    // Evaluates the loop at (t, x) so the torques and forces belong to the sample.
    loop.derivative(t, x, hist_m, hist_s, k4);
    ts.t.push_back(t);
    ts.delay.push_back(loop.delay(t));
    ts.qm.emplace_back(x.segment(0, n));
    ts.dqm.emplace_back(x.segment(n, n));
    ts.qs.emplace_back(x.segment(2 * n, n));
    ts.dqs.emplace_back(x.segment(3 * n, n));
    ts.tip_m.push_back(loop.tip_m);
    ts.tip_s.push_back(loop.tip_s);
    ts.f_human.push_back(loop.f_h);
    ts.f_wall.push_back(loop.f_w);
    ts.tau_m.push_back(loop.tau_m);
    ts.tau_s.push_back(loop.tau_s);
  };
  const std::size_t samples = static_cast<std::size_t>(steps / every + 2);
  for (auto* v : {&ts.t, &ts.delay}) v->reserve(samples);
  record(0);
  r.max_slave_y = loop.tip_s.y();
  long clipped_steps = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    // Classical RK4 (the stage values of the delayed positions come from the history).
    if (loop.derivative(t, x, hist_m, hist_s, k1)) ++clipped_steps;
    y = x + (h / 2) * k1;
    loop.derivative(t + h / 2, y, hist_m, hist_s, k2);
    y = x + (h / 2) * k2;
    loop.derivative(t + h / 2, y, hist_m, hist_s, k3);
    y = x + h * k3;
    loop.derivative(t + h, y, hist_m, hist_s, k4);
    x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    const double t_next = static_cast<double>(k + 1) * h;
    if (!x.allFinite()) {
      throw std::runtime_error(
          fmt::format("teleoperation simulation: the state became non-finite at t = {} s", t_next));
    }
    hist_m.push(x.segment(0, n));
    hist_s.push(x.segment(2 * n, n));
    // Slave tip height at the step end (from the forward kinematics).
    const double ys = tip_position(problem.slave, x.segment(2 * n, n)).y();
    r.max_slave_y = std::max(r.max_slave_y, ys);
    if (ys > s.wall_y && !r.first_contact_seconds) r.first_contact_seconds = t_next;
    if ((k + 1) % every == 0 || k + 1 == steps) record(t_next);
  }
  r.steps = steps;
  r.max_penetration = std::max(0.0, r.max_slave_y - s.wall_y);
  r.saturated_fraction =
      steps > 0 ? static_cast<double>(clipped_steps) / static_cast<double>(steps) : 0;
  return r;
}

void write_csv(const TimeSeries& ts, std::ostream& out) {
  const Eigen::Index n = ts.qm.empty() ? 0 : ts.qm.front().size();
  std::string header = "t,delay";
  for (const char* v : {"qm", "qs", "dqm", "dqs"}) {
    for (Eigen::Index j = 1; j <= n; ++j) header += fmt::format(",{}{}", v, j);
  }
  header += ",xm,ym,xs,ys,fhx,fhy,fwx,fwy";
  for (const char* v : {"tau_m", "tau_s"}) {
    for (Eigen::Index j = 1; j <= n; ++j) header += fmt::format(",{}{}", v, j);
  }
  header += ",e_norm\n";
  out << header;
  std::string line;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    line = fmt::format("{:.6f},{:.9g}", ts.t[i], ts.delay[i]);
    for (const auto* v : {&ts.qm, &ts.qs, &ts.dqm, &ts.dqs}) {
      for (Eigen::Index j = 0; j < n; ++j) line += fmt::format(",{:.12g}", (*v)[i](j));
    }
    for (const auto* v : {&ts.tip_m, &ts.tip_s, &ts.f_human, &ts.f_wall}) {
      line += fmt::format(",{:.12g},{:.12g}", (*v)[i].x(), (*v)[i].y());
    }
    for (const auto* v : {&ts.tau_m, &ts.tau_s}) {
      for (Eigen::Index j = 0; j < n; ++j) line += fmt::format(",{:.12g}", (*v)[i](j));
    }
    line += fmt::format(",{:.12g}\n", (ts.qm[i] - ts.qs[i]).norm());
    out << line;
  }
}

void write_csv(const TimeSeries& series, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  write_csv(series, out);
  out.close();
  if (!out) throw std::runtime_error(fmt::format("error writing {}", path.string()));
}

std::string simulation_plot_script(const std::string& csv,
                                   const std::string& output,
                                   const std::string& terminal,
                                   Eigen::Index n,
                                   double y_wall) {
  // Columns of write_csv: 1 t, 2 delay, 3.. qm, qs, dqm, dqs (n each), then xm ym xs ys,
  // fhx fhy fwx fwy, τm, τs, e_norm.
  const Eigen::Index c_qm = 3, c_qs = 3 + n, c_tip = 3 + 4 * n, c_f = c_tip + 4;
  const Eigen::Index c_e = c_f + 4 + 2 * n;
  std::string plot_q = "plot ";
  for (Eigen::Index j = 0; j < n; ++j) {
    plot_q += fmt::format(
        "{}{} using 1:{} with lines title 'qm{}', '' using 1:{} with lines "
        "dashtype 2 title 'qs{}'",
        j ? ", " : "",
        csv,
        c_qm + j,
        j + 1,
        c_qs + j,
        j + 1);
  }
  return fmt::format(
      "set terminal {term} size 1000,1000\n"
      "set output {out}\n"
      "set datafile separator ','\n"
      "set key autotitle columnhead\n"
      "set grid\n"
      "set offsets graph 0, 0, 0.05, 0.05\n"
      "set multiplot layout 3,1 title 'bilateral teleoperation, saturated P+d, sawtooth delay'\n"
      "set ylabel 'joint angle [rad]'\n"
      "{plot_q}\n"
      "set ylabel 'error [rad] / height [m]'\n"
      "plot {csv} using 1:{ce} with lines title '|qm - qs|', '' using 1:{ym} with lines title "
      "'master tip y', '' using 1:{ys} with lines title 'slave tip y', {wall} with lines dashtype "
      "3 "
      "title 'wall'\n"
      "set ylabel 'force [N]'\n"
      "set xlabel 't [s]'\n"
      "plot {csv} using 1:{fh} with lines title 'human f_y (master)', '' using 1:{fw} with lines "
      "title 'wall f_y (slave)'\n"
      "unset multiplot\n",
      fmt::arg("term", terminal),
      fmt::arg("out", output),
      fmt::arg("plot_q", plot_q),
      fmt::arg("csv", csv),
      fmt::arg("ce", c_e),
      fmt::arg("ym", c_tip + 1),
      fmt::arg("ys", c_tip + 3),
      fmt::arg("wall", y_wall),
      fmt::arg("fh", c_f + 1),
      fmt::arg("fw", c_f + 3));
}

}  // namespace delaylmi::problems::teleoperation
