#include "problems/delay_system/delay_system_problem.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <fmt/core.h>
#include <toml++/toml.h>

#include <analysis/delay/bessel_legendre_hierarchy.hpp>
#include <problems/arm_joint/data_error.hpp>

#include "../../common/src/toml_reader.hpp"

namespace delaylmi::problems::delay_system {
namespace {

using Error = DelaySystemDataError;

// Typed reads with messages "<origin>:<line>:<col>: key 'table.key': …" (the shared ones of
// problems/common/src/toml_reader.hpp, and the delay file's own).
class Reader : public common::TomlReader<Error> {
 public:
  using TomlReader::TomlReader;

  const toml::table* table(const toml::table& parent, std::string_view name,
                           std::string_view full) const {
    const toml::node* n = parent.get(name);
    if (n == nullptr) return nullptr;
    const toml::table* t = n->as_table();
    if (t == nullptr) throw Error(where(*n, full) + ": expected a table");
    return t;
  }

  // Rejects keys of `t` not in `allowed`.
  void only(const toml::table& t, std::string_view prefix,
            std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, n] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      std::string list;
      for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      const std::string key = prefix.empty() ? std::string(k.str())
                                             : fmt::format("{}.{}", prefix, k.str());
      throw Error(fmt::format("{}: unknown key (expected one of {})", where(n, key), list));
    }
  }

  PrintedNumber printed(const toml::node& n, std::string_view key) const {
    try {
      return arm_joint::parse_printed(string(n, key), where(n, key));
    } catch (const arm_joint::DataError& e) {
      throw Error(e.what());
    }
  }

  // A square matrix as an array of rows, every entry a finite number; `size` < 0: any size.
  Eigen::MatrixXd matrix(const toml::node& n, std::string_view key, Eigen::Index size) const {
    const toml::array* rows = n.as_array();
    if (rows == nullptr || rows->empty())
      throw Error(where(n, key) + ": expected a square matrix as an array of rows");
    const auto r = static_cast<Eigen::Index>(rows->size());
    if (size >= 0 && r != size)
      throw Error(where(n, key) + fmt::format(": has {} rows, expected {} (the size of A)", r, size));
    Eigen::MatrixXd M(r, r);
    for (Eigen::Index i = 0; i < r; ++i) {
      const toml::array* row = (*rows)[static_cast<std::size_t>(i)].as_array();
      if (row == nullptr || static_cast<Eigen::Index>(row->size()) != r) {
        throw Error(where(n, key) +
                    fmt::format(": row {} is not {} numbers (the matrix must be square)", i + 1, r));
      }
      for (Eigen::Index j = 0; j < r; ++j) {
        const toml::node& x = (*row)[static_cast<std::size_t>(j)];
        const auto v = x.value<double>();
        if (!v || !std::isfinite(*v)) {
          throw Error(fmt::format("{}: entry ({},{}) is not a finite number", where(n, key),
                                  i + 1, j + 1));
        }
        M(i, j) = *v;
      }
    }
    return M;
  }
};

void read_system(const Reader& r, DelaySystemProblem& out) {
  const toml::table* sys = r.table(r.root(), "system", "system");
  if (sys == nullptr) throw Error(fmt::format("{}: missing table [system]", r.origin()));
  r.only(*sys, "system", {"A", "Ad", "delay"});
  const toml::node* a = sys->get("A");
  if (a == nullptr) throw Error(fmt::format("{}: [system] needs the key 'A'", r.origin()));
  out.system.A = r.matrix(*a, "system.A", -1);
  const Eigen::Index n = out.system.A.rows();
  const toml::node* ad = sys->get("Ad");
  const toml::node* delays = sys->get("delay");
  if (ad != nullptr && delays != nullptr) {
    throw Error(r.where(*delays, "system.delay") +
                ": give either 'Ad' (one delay) or [[system.delay]] tables, not both");
  }
  if (ad != nullptr) {
    out.system.delays.push_back({r.matrix(*ad, "system.Ad", n), 1.0});
  } else if (delays != nullptr) {
    const toml::array* list = delays->as_array();
    if (list == nullptr || list->empty() || !list->is_array_of_tables())
      throw Error(r.where(*delays, "system.delay") + ": expected [[system.delay]] tables");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const toml::table& t = *(*list)[i].as_table();
      const std::string prefix = fmt::format("system.delay[{}]", i + 1);
      r.only(t, prefix, {"matrix", "nominal"});
      const toml::node* m = t.get("matrix");
      const toml::node* h = t.get("nominal");
      if (m == nullptr || h == nullptr)
        throw Error(fmt::format("{}: {} needs the keys 'matrix' and 'nominal'", r.origin(), prefix));
      const double nominal = r.number(*h, prefix + ".nominal");
      if (nominal < 0) throw Error(r.where(*h, prefix + ".nominal") + ": a delay must be ≥ 0");
      out.system.delays.push_back({r.matrix(*m, prefix + ".matrix", n), nominal});
    }
  } else {
    throw Error(fmt::format("{}: [system] needs 'Ad' or [[system.delay]] tables", r.origin()));
  }
}

void read_analysis(const Reader& r, DelaySystemProblem& out) {
  const toml::table* t = r.table(r.root(), "analysis", "analysis");
  if (t == nullptr) return;
  r.only(*t, "analysis", {"orders", "start_delay", "tolerance"});
  if (const toml::node* o = t->get("orders")) {
    const toml::array* a = o->as_array();
    if (a == nullptr || a->empty())
      throw Error(r.where(*o, "analysis.orders") + ": expected a non-empty array of integers");
    out.orders.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = (*a)[i].value_exact<int64_t>();
      if (!v || *v < 0 || *v > analysis::delay::kMaxLegendreOrder) {
        throw Error(fmt::format("{}: entry {} is not an integer in 0..{}",
                                r.where(*o, "analysis.orders"), i + 1,
                                analysis::delay::kMaxLegendreOrder));
      }
      const int N = static_cast<int>(*v);
      if (std::find(out.orders.begin(), out.orders.end(), N) != out.orders.end())
        throw Error(fmt::format("{}: order {} is listed twice", r.where(*o, "analysis.orders"), N));
      out.orders.push_back(N);
    }
  }
  if (const toml::node* s = t->get("start_delay")) {
    out.start_delay = r.number(*s, "analysis.start_delay");
    if (!(out.start_delay > 0)) throw Error(r.where(*s, "analysis.start_delay") + ": expected > 0");
  }
  if (const toml::node* s = t->get("tolerance")) {
    out.tolerance = r.number(*s, "analysis.tolerance");
    if (!(out.tolerance > 0 && out.tolerance < 1))
      throw Error(r.where(*s, "analysis.tolerance") + ": expected 0 < tolerance < 1");
  }
}

void read_published(const Reader& r, DelaySystemProblem& out) {
  const toml::table* t = r.table(r.root(), "published", "published");
  if (t == nullptr) return;
  r.only(*t, "published", {"delay_margin", "stability_interval", "max_delay"});
  if (const toml::node* d = t->get("delay_margin"))
    out.published.delay_margin = r.printed(*d, "published.delay_margin");
  if (const toml::node* s = t->get("stability_interval")) {
    const toml::array* a = s->as_array();
    if (a == nullptr || a->size() != 2)
      throw Error(r.where(*s, "published.stability_interval") + ": expected [\"lower\", \"upper\"]");
    out.published.stability_interval = {r.printed((*a)[0], "published.stability_interval"),
                                        r.printed((*a)[1], "published.stability_interval")};
  }
  if (const toml::table* m = r.table(*t, "max_delay", "published.max_delay")) {
    for (const auto& [k, n] : *m) {
      const std::string key = fmt::format("published.max_delay.{}", k.str());
      const std::string_view s = k.str();
      int N = -1;
      if (s.size() >= 2 && s[0] == 'N' &&
          std::all_of(s.begin() + 1, s.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        N = std::stoi(std::string(s.substr(1)));
      }
      if (N < 0 || N > analysis::delay::kMaxLegendreOrder)
        throw Error(r.where(n, key) + ": expected a key N0 … N8 (the Legendre order)");
      out.published.max_delay[N] = r.printed(n, key);
    }
  }
}

}  // namespace

DelaySystemProblem parse_delay_system(std::string_view toml_text, std::string_view origin) {
  const Reader r(toml_text, origin);
  r.only(r.root(), "", {"source", "system", "analysis", "published"});
  DelaySystemProblem out;
  out.origin = std::string(origin);
  if (const toml::table* s = r.table(r.root(), "source", "source")) {
    r.only(*s, "source", {"title", "reference"});
    if (const toml::node* n = s->get("title")) out.title = r.string(*n, "source.title");
    if (const toml::node* n = s->get("reference")) out.reference = r.string(*n, "source.reference");
  }
  read_system(r, out);
  read_analysis(r, out);
  read_published(r, out);
  try {
    out.system.validate();
  } catch (const analysis::delay::InvalidDelaySystem& e) {
    throw Error(fmt::format("{}: {}", r.origin(), e.what()));
  }
  return out;
}

DelaySystemProblem load_delay_system(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open the file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_delay_system(text.str(), path.string());
}

}  // namespace delaylmi::problems::delay_system
