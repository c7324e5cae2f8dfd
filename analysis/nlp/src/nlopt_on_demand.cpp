// NLopt's C interface, loaded the first time an NLopt optimiser runs instead of at start-up.
//
// Only `receptance --optimizer nlopt` uses NLopt, but a linked libnlopt.so is mapped and
// relocated by every delaylmi process (≈ 0.2 ms of start-up here, 5–10 % of a small SDP
// solve). This file defines the C entry points that nlopt.hpp's inline C++ wrapper calls
// (the exact list `nm -u` shows for nlopt_solver.cpp.o; a new one is a link error, not a silent
// difference), with NLopt's own prototypes from <nlopt.h>, and forwards each to the shared
// library opened on the first call. Same library, same results: only the moment of loading
// changes. As for Ipopt (ipopt_solver.cpp): the library found at configure time first, then the
// run-time linker's search by soname; minimize_nlopt reports nlopt_load_error() if neither loads.
#include "nlopt_on_demand.hpp"

#include <string>

#include <fmt/core.h>
#include <nlopt.h>

#include "dynamic_library.hpp"

namespace delaylmi::analysis::nlp::detail {
namespace {

struct NloptApi {
  decltype(&::nlopt_create) create = nullptr;
  decltype(&::nlopt_destroy) destroy = nullptr;
  decltype(&::nlopt_get_dimension) get_dimension = nullptr;
  decltype(&::nlopt_get_errmsg) get_errmsg = nullptr;
  decltype(&::nlopt_optimize) optimize = nullptr;
  decltype(&::nlopt_set_force_stop) set_force_stop = nullptr;
  decltype(&::nlopt_set_lower_bounds) set_lower_bounds = nullptr;
  decltype(&::nlopt_set_maxeval) set_maxeval = nullptr;
  decltype(&::nlopt_set_min_objective) set_min_objective = nullptr;
  decltype(&::nlopt_set_munge) set_munge = nullptr;
  decltype(&::nlopt_set_stopval) set_stopval = nullptr;
  decltype(&::nlopt_set_upper_bounds) set_upper_bounds = nullptr;
  decltype(&::nlopt_set_xtol_rel) set_xtol_rel = nullptr;
  decltype(&::nlopt_srand) srand = nullptr;
  std::string error;  // why NLopt is unavailable (empty when loaded)
};

template <class F>
void resolve(void* lib, const char* name, F& f, std::string& error) {
  detail::resolve(lib, name, "NLopt", f, error);
}

NloptApi load_nlopt() {
  NloptApi api;
  std::string tried;
  void* lib = open_first({DELAYLMI_NLOPT_LIBRARY, "libnlopt.so.0", "libnlopt.so"}, tried);
  if (lib == nullptr) {
    api.error =
        fmt::format("NLopt could not be loaded (install the Debian package libnlopt0): {}", tried);
    return api;
  }
  // The handle stays open for the life of the process (NLopt keeps a process-wide generator).
  resolve(lib, "nlopt_create", api.create, api.error);
  resolve(lib, "nlopt_destroy", api.destroy, api.error);
  resolve(lib, "nlopt_get_dimension", api.get_dimension, api.error);
  resolve(lib, "nlopt_get_errmsg", api.get_errmsg, api.error);
  resolve(lib, "nlopt_optimize", api.optimize, api.error);
  resolve(lib, "nlopt_set_force_stop", api.set_force_stop, api.error);
  resolve(lib, "nlopt_set_lower_bounds", api.set_lower_bounds, api.error);
  resolve(lib, "nlopt_set_maxeval", api.set_maxeval, api.error);
  resolve(lib, "nlopt_set_min_objective", api.set_min_objective, api.error);
  resolve(lib, "nlopt_set_munge", api.set_munge, api.error);
  resolve(lib, "nlopt_set_stopval", api.set_stopval, api.error);
  resolve(lib, "nlopt_set_upper_bounds", api.set_upper_bounds, api.error);
  resolve(lib, "nlopt_set_xtol_rel", api.set_xtol_rel, api.error);
  resolve(lib, "nlopt_srand", api.srand, api.error);
  return api;
}

const NloptApi& api() {
  static const NloptApi loaded = load_nlopt();  // thread-safe initialisation
  return loaded;
}

}  // namespace

const std::string& nlopt_load_error() { return api().error; }

}  // namespace delaylmi::analysis::nlp::detail

// The entry points themselves. minimize_nlopt checks nlopt_load_error() before the first call,
// so none of them runs without the library; nlopt_create still fails safely (NULL: nlopt.hpp
// throws) if it were called anyway.
using delaylmi::analysis::nlp::detail::api;

extern "C" {

nlopt_opt nlopt_create(nlopt_algorithm algorithm, unsigned n) {
  return api().error.empty() ? api().create(algorithm, n) : nullptr;
}
void nlopt_destroy(nlopt_opt opt) { api().destroy(opt); }
unsigned nlopt_get_dimension(const nlopt_opt opt) { return api().get_dimension(opt); }
const char* nlopt_get_errmsg(nlopt_opt opt) { return api().get_errmsg(opt); }
nlopt_result nlopt_optimize(nlopt_opt opt, double* x, double* opt_f) {
  return api().optimize(opt, x, opt_f);
}
nlopt_result nlopt_set_force_stop(nlopt_opt opt, int val) { return api().set_force_stop(opt, val); }
nlopt_result nlopt_set_lower_bounds(nlopt_opt opt, const double* lb) {
  return api().set_lower_bounds(opt, lb);
}
nlopt_result nlopt_set_maxeval(nlopt_opt opt, int maxeval) {
  return api().set_maxeval(opt, maxeval);
}
nlopt_result nlopt_set_min_objective(nlopt_opt opt, nlopt_func f, void* f_data) {
  return api().set_min_objective(opt, f, f_data);
}
void nlopt_set_munge(nlopt_opt opt, nlopt_munge munge_on_destroy, nlopt_munge munge_on_copy) {
  api().set_munge(opt, munge_on_destroy, munge_on_copy);
}
nlopt_result nlopt_set_stopval(nlopt_opt opt, double stopval) {
  return api().set_stopval(opt, stopval);
}
nlopt_result nlopt_set_upper_bounds(nlopt_opt opt, const double* ub) {
  return api().set_upper_bounds(opt, ub);
}
nlopt_result nlopt_set_xtol_rel(nlopt_opt opt, double tol) { return api().set_xtol_rel(opt, tol); }
void nlopt_srand(unsigned long seed) {
  if (api().error.empty()) api().srand(seed);
}

}  // extern "C"
