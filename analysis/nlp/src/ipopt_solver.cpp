// The only file that touches Ipopt: an adapter from nlp::SmoothProblem to Ipopt's C interface.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <IpStdCInterface.h>
#include <fmt/core.h>

#include "analysis/nlp/smooth_problem.hpp"

namespace delaylmi::analysis::nlp {
namespace {

// Ipopt's representation of an absent bound (its default nlp_upper_bound_inf is 1e19).
constexpr double kInfinity = 1e20;

double clamp_inf(double v) { return std::isfinite(v) ? v : (v > 0 ? kInfinity : -kInfinity); }

const char* status_sentence(ApplicationReturnStatus status) {
  switch (status) {
    case Solve_Succeeded:
      return "optimal solution found";
    case Solved_To_Acceptable_Level:
      return "solved to an acceptable level";
    case Infeasible_Problem_Detected:
      return "converged to a point of local infeasibility";
    case Search_Direction_Becomes_Too_Small:
      return "stopped at a tiny step";
    case Diverging_Iterates:
      return "iterates diverging";
    case User_Requested_Stop:
      return "stopped by a callback";
    case Maximum_Iterations_Exceeded:
      return "iteration limit reached";
    case Maximum_CpuTime_Exceeded:
      return "time limit reached";
    case Restoration_Failed:
      return "restoration phase failed";
    case Error_In_Step_Computation:
      return "error in step computation";
    case Invalid_Number_Detected:
      return "a callback returned a non-finite number";
    case Not_Enough_Degrees_Of_Freedom:
      return "not enough degrees of freedom";
    case Invalid_Problem_Definition:
      return "invalid problem definition";
    case Invalid_Option:
      return "an option was rejected";
    default:
      return "internal error";
  }
}

// What the callbacks see (Ipopt's user_data).
struct Context {
  const SmoothProblem& p;
  SmoothOutcome& out;
  int iterations = 0;

  bool check(bool ok, const char* what) {
    if (!ok && out.message.empty())
      out.message = fmt::format("the {} could not be evaluated (non-finite)", what);
    return ok;
  }
};

Context& ctx(UserDataPtr user_data) { return *static_cast<Context*>(user_data); }

Eigen::Map<const Eigen::VectorXd> map(Index n, const Number* x) {
  return {x, static_cast<Eigen::Index>(n)};
}

Bool eval_f(Index n, Number* x, Bool /*new_x*/, Number* obj_value, UserDataPtr user_data) {
  Context& c = ctx(user_data);
  ++c.out.evaluations;
  return c.check(c.p.objective(map(n, x), *obj_value) && std::isfinite(*obj_value), "objective")
             ? TRUE
             : FALSE;
}

Bool eval_grad_f(Index n, Number* x, Bool /*new_x*/, Number* grad_f, UserDataPtr user_data) {
  Context& c = ctx(user_data);
  Eigen::VectorXd g(n);
  if (!c.check(c.p.gradient(map(n, x), g) && g.allFinite(), "objective gradient")) return FALSE;
  Eigen::Map<Eigen::VectorXd>(grad_f, n) = g;
  return TRUE;
}

Bool eval_g(Index n, Number* x, Bool /*new_x*/, Index m, Number* g, UserDataPtr user_data) {
  Context& c = ctx(user_data);
  ++c.out.evaluations;
  Eigen::VectorXd v(m);
  if (!c.check(c.p.constraints(map(n, x), v) && v.allFinite(), "constraints")) return FALSE;
  Eigen::Map<Eigen::VectorXd>(g, m) = v;
  return TRUE;
}

Bool eval_jac_g(Index n,
                Number* x,
                Bool /*new_x*/,
                Index m,
                Index /*nele_jac*/,
                Index* iRow,
                Index* jCol,
                Number* values,
                UserDataPtr user_data) {
  if (values == nullptr) {  // the structure: dense, row by row
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        iRow[k] = i;
        jCol[k] = j;
      }
    }
    return TRUE;
  }
  Context& c = ctx(user_data);
  Eigen::MatrixXd J(m, n);
  if (!c.check(c.p.jacobian(map(n, x), J) && J.allFinite(), "constraint Jacobian")) return FALSE;
  Index k = 0;
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j < n; ++j) values[k++] = J(i, j);
  }
  return TRUE;
}

Bool eval_h(Index n,
            Number* x,
            Bool /*new_x*/,
            Number obj_factor,
            Index m,
            Number* lambda,
            Bool /*new_lambda*/,
            Index /*nele_hess*/,
            Index* iRow,
            Index* jCol,
            Number* values,
            UserDataPtr user_data) {
  if (values == nullptr) {  // the structure: the lower triangle, row by row
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) {
        iRow[k] = i;
        jCol[k] = j;
      }
    }
    return TRUE;
  }
  Context& c = ctx(user_data);
  if (!c.p.hessian) return FALSE;  // not called: limited-memory BFGS is set then
  Eigen::MatrixXd H(n, n);
  const Eigen::Map<const Eigen::VectorXd> l(lambda, m);
  if (!c.check(c.p.hessian(map(n, x), obj_factor, l, H) && H.allFinite(),
               "Hessian of the Lagrangian")) {
    return FALSE;
  }
  Index k = 0;
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j <= i; ++j) values[k++] = H(i, j);
  }
  return TRUE;
}

Bool intermediate(Index /*alg_mod*/,
                  Index iter_count,
                  Number /*obj_value*/,
                  Number /*inf_pr*/,
                  Number /*inf_du*/,
                  Number /*mu*/,
                  Number /*d_norm*/,
                  Number /*regularization_size*/,
                  Number /*alpha_du*/,
                  Number /*alpha_pr*/,
                  Index /*ls_trials*/,
                  UserDataPtr user_data) {
  Context& c = ctx(user_data);
  c.iterations = std::max(c.iterations, static_cast<int>(iter_count));
  return TRUE;
}

// Owns an IpoptProblem.
class Problem {
 public:
  explicit Problem(IpoptProblem p) : p_(p) {}
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  ~Problem() {
    if (p_ != nullptr) FreeIpoptProblem(p_);
  }
  [[nodiscard]] IpoptProblem get() const { return p_; }

  // Ipopt's C interface takes char*; it copies the strings.
  void set(std::string key, std::string value) {
    require(AddIpoptStrOption(p_, key.data(), value.data()) != FALSE, key);
  }
  void set(std::string key, int value) {
    require(AddIpoptIntOption(p_, key.data(), value) != FALSE, key);
  }
  void set(std::string key, double value) {
    require(AddIpoptNumOption(p_, key.data(), value) != FALSE, key);
  }

 private:
  static void require(bool ok, const std::string& key) {
    if (!ok)
      throw std::invalid_argument(fmt::format("nlp::solve_ipopt: Ipopt rejected option {}", key));
  }
  IpoptProblem p_;
};

}  // namespace

SmoothOutcome solve_ipopt(const SmoothProblem& problem, const IpoptSettings& settings) {
  const Eigen::Index n = problem.x_start.size();
  const Eigen::Index m = problem.g_lower.size();
  if (n == 0 || problem.x_lower.size() != n || problem.x_upper.size() != n ||
      problem.g_upper.size() != m || !problem.objective || !problem.gradient ||
      (m > 0 && (!problem.constraints || !problem.jacobian))) {
    throw std::invalid_argument(
        "nlp::solve_ipopt: inconsistent problem sizes or missing callbacks");
  }
  SmoothOutcome out;
  Eigen::VectorXd xl = problem.x_lower.unaryExpr(&clamp_inf);
  Eigen::VectorXd xu = problem.x_upper.unaryExpr(&clamp_inf);
  Eigen::VectorXd gl = problem.g_lower.unaryExpr(&clamp_inf);
  Eigen::VectorXd gu = problem.g_upper.unaryExpr(&clamp_inf);
  const auto ni = static_cast<Index>(n);
  const auto mi = static_cast<Index>(m);
  Problem ip(CreateIpoptProblem(ni,
                                xl.data(),
                                xu.data(),
                                mi,
                                gl.data(),
                                gu.data(),
                                ni * mi,
                                ni * (ni + 1) / 2,
                                /*C-style indices*/ 0,
                                &eval_f,
                                &eval_g,
                                &eval_grad_f,
                                &eval_jac_g,
                                &eval_h));
  if (ip.get() == nullptr) {
    out.message = "Ipopt rejected the problem definition";
    return out;
  }
  ip.set("option_file_name", std::string());  // no ipopt.opt from the working directory
  ip.set("print_level", settings.print_level);
  ip.set("sb", std::string("yes"));  // no banner: the library never prints
  ip.set("max_iter", settings.max_iterations);
  ip.set("tol", settings.tolerance);
  if (!problem.hessian) ip.set("hessian_approximation", std::string("limited-memory"));
  Context c{problem, out};
  SetIntermediateCallback(ip.get(), &intermediate);

  Eigen::VectorXd x = problem.x_start;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m);
  double objective = 0;
  const ApplicationReturnStatus status = IpoptSolve(
      ip.get(), x.data(), m > 0 ? g.data() : nullptr, &objective, nullptr, nullptr, nullptr, &c);
  out.iterations = c.iterations;
  out.converged = status == Solve_Succeeded || status == Solved_To_Acceptable_Level;
  if (out.evaluations > 0) {
    out.x = x;
    out.objective = objective;
    double viol = 0;
    for (Eigen::Index i = 0; i < m; ++i)
      viol = std::max({viol, problem.g_lower(i) - g(i), g(i) - problem.g_upper(i)});
    out.max_violation = viol;
  }
  if (out.message.empty()) out.message = status_sentence(status);
  return out;
}

}  // namespace delaylmi::analysis::nlp
