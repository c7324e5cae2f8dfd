#pragma once
// Internal to problems/: the typed TOML reads shared by the problem-file readers
// (problems/teleoperation, problems/delay_system), with messages
// "<origin>:<line>:<col>: key '<key>': …". Not installed (toml++ is a private dependency).

#include <cmath>
#include <string>
#include <string_view>

#include <fmt/core.h>
#include <toml++/toml.h>

namespace delaylmi::problems::common {

/// One parsed file; `Error` is the reader's exception type (constructed from a message).
template <class Error>
class TomlReader {
 public:
  TomlReader(std::string_view text, std::string_view origin) : origin_(origin) {
    try {
      root_ = toml::parse(text, origin);
    } catch (const toml::parse_error& e) {
      throw Error(fmt::format("{}:{}:{}: {}", origin_, e.source().begin.line,
                              e.source().begin.column, e.description()));
    }
  }

  [[nodiscard]] const std::string& origin() const { return origin_; }
  [[nodiscard]] const toml::table& root() const { return root_; }

  /// "<origin>:<line>:<col>: key '<key>'" (`key` the full dotted name).
  [[nodiscard]] std::string where(const toml::node& n, std::string_view key) const {
    return fmt::format("{}:{}:{}: key '{}'", origin_, n.source().begin.line,
                       n.source().begin.column, key);
  }

  [[nodiscard]] double number(const toml::node& n, std::string_view key) const {
    const auto v = n.value<double>();
    if (!v || !std::isfinite(*v)) throw Error(where(n, key) + ": expected a finite number");
    return *v;
  }

  [[nodiscard]] std::string string(const toml::node& n, std::string_view key) const {
    const auto v = n.value<std::string>();
    if (!v) throw Error(where(n, key) + ": expected a string");
    return *v;
  }

 private:
  std::string origin_;
  toml::table root_;
};

}  // namespace delaylmi::problems::common
