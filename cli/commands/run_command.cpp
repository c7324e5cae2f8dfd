#include "commands/run_command.hpp"

#include <new>
#include <stdexcept>

#include <fmt/core.h>

#include "commands/json_file.hpp"

namespace delaylmi::cli {

void run_command(const std::string& name,
                 const std::string& json_path,
                 const CommandWork& work,
                 int out_of_memory_exit) {
  nlohmann::json json;
  int code = kExitOk;
  try {
    code = work(json);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    throw CLI::RuntimeError(kExitInvalidInput);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: {}: out of memory\n", name);
    throw CLI::RuntimeError(out_of_memory_exit);
  } catch (const CLI::Error&) {
    throw;  // a command's own exit code (write_json's, for one)
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}: {}\n", name, e.what());
    throw CLI::RuntimeError(kExitFailure);
  }
  if (!json.is_null()) write_json(json_path, json);
  if (code != kExitOk) throw CLI::RuntimeError(code);
}

}  // namespace delaylmi::cli
