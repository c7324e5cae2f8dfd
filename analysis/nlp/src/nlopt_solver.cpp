// The only file that includes NLopt: an adapter from a derivative-free minimisation to NLopt.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>
#include <nlopt.hpp>

#include "analysis/nlp/derivative_free.hpp"

namespace delaylmi::analysis::nlp {
namespace {

struct Context {
  const std::function<double(const Eigen::VectorXd&)>* f = nullptr;
  int evaluations = 0;
  bool non_finite = false;
  Eigen::VectorXd best_x;
  double best = std::numeric_limits<double>::infinity();
};

double trampoline(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ++ctx->evaluations;
  const Eigen::Map<const Eigen::VectorXd> v(x, static_cast<Eigen::Index>(n));
  const double f = (*ctx->f)(v);
  if (std::isnan(f)) {
    ctx->non_finite = true;
    throw nlopt::forced_stop();
  }
  if (f < ctx->best) {
    ctx->best = f;
    ctx->best_x = v;
  }
  return f;
}

nlopt::algorithm to_nlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kIsres:
      return nlopt::GN_ISRES;
    case NloptAlgorithm::kCrs2:
      return nlopt::GN_CRS2_LM;
    case NloptAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case NloptAlgorithm::kNelderMead:
      return nlopt::LN_NELDERMEAD;
  }
  return nlopt::LN_COBYLA;
}

const char* result_sentence(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stop value reached";
    case nlopt::FTOL_REACHED:
      return "function tolerance reached";
    case nlopt::XTOL_REACHED:
      return "step tolerance reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget used";
    case nlopt::MAXTIME_REACHED:
      return "time limit reached";
    default:
      return "failed";
  }
}

}  // namespace

std::string_view to_string(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kIsres:
      return "GN_ISRES";
    case NloptAlgorithm::kCrs2:
      return "GN_CRS2_LM";
    case NloptAlgorithm::kCobyla:
      return "LN_COBYLA";
    case NloptAlgorithm::kNelderMead:
      return "LN_NELDERMEAD";
  }
  return "unknown";
}

NloptOutcome minimize_nlopt(const std::function<double(const Eigen::VectorXd&)>& f,
                            const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper,
                            const Eigen::VectorXd& start,
                            NloptAlgorithm algorithm,
                            const NloptSettings& settings) {
  const Eigen::Index n = start.size();
  if (n == 0 || lower.size() != n || upper.size() != n || settings.max_evaluations < 1) {
    throw std::invalid_argument("nlp::minimize_nlopt: inconsistent sizes or an empty budget");
  }
  // NLopt's stochastic algorithms draw from one process-wide generator; seeding it here keeps
  // each run reproducible (calls from several threads at once would not be).
  nlopt::srand(static_cast<unsigned long>(settings.seed));
  nlopt::opt opt(to_nlopt(algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_stopval(settings.stop_value);
  opt.set_xtol_rel(settings.x_tolerance_rel);
  Context ctx;
  ctx.f = &f;
  opt.set_min_objective(trampoline, &ctx);
  std::vector<double> x(start.data(), start.data() + n);
  NloptOutcome out;
  double value = 0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    out.success = r > 0;
    out.message = result_sentence(r);
  } catch (const nlopt::forced_stop&) {
    out.message = ctx.non_finite ? "the objective returned a non-finite value" : "stopped";
  } catch (const std::exception& e) {
    out.message = fmt::format("NLopt failed: {}", e.what());
  }
  out.evaluations = ctx.evaluations;
  if (ctx.best_x.size() == n) {
    out.x = ctx.best_x;
    out.objective = ctx.best;
  } else {
    out.x = start;
    out.objective = std::numeric_limits<double>::infinity();
  }
  return out;
}

}  // namespace delaylmi::analysis::nlp
