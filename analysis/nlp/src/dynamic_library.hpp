#pragma once
// Opening an optional library at run time (dlopen), shared by the Ipopt and NLopt adapters:
// the library found at configure time first, then the run-time linker's search by soname.
#include <dlfcn.h>
#include <sys/auxv.h>

#include <initializer_list>
#include <string>

#include <fmt/core.h>

namespace delaylmi::analysis::nlp::detail {

/// The first of `names` that opens (empty names are skipped), kept open for the life of the
/// process; nullptr if none does, with every attempt's reason in `tried`.
inline void* open_first(std::initializer_list<const char*> names, std::string& tried) {
  // A statically linked process (no run-time linker: AT_BASE = 0) cannot load shared
  // libraries: glibc's static dlopen maps a second, uninitialised C library, in which NLopt and
  // Ipopt crash. The static `delaylmi` runs such commands in its dynamic twin (cli/delegate/);
  // this is the clear error for any other way of getting here.
  if (getauxval(AT_BASE) == 0) {
    tried = "this process is linked statically and cannot load shared libraries";
    return nullptr;
  }
  for (const char* name : names) {
    if (name[0] == '\0') continue;
    if (void* lib = dlopen(name, RTLD_NOW | RTLD_LOCAL); lib != nullptr) return lib;
    const char* why = dlerror();
    tried += fmt::format("{}{}", tried.empty() ? "" : "; ", why != nullptr ? why : name);
  }
  return nullptr;
}

/// f = the symbol `name` of `lib`; the first missing symbol is recorded in `error`.
template <class F>
bool resolve(void* lib, const char* name, const char* library, F& f, std::string& error) {
  f = reinterpret_cast<F>(dlsym(lib, name));
  if (f == nullptr && error.empty()) {
    error = fmt::format("the {} library has no symbol {}", library, name);
  }
  return f != nullptr;
}

}  // namespace delaylmi::analysis::nlp::detail
