// The [sweep] table of a problem file and the problem file at one point (sweep/sweep.hpp).
#include <sweep/sweep.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace delaylmi::sweep {
namespace {

constexpr std::size_t kMaxPoints = 10'000'000;
constexpr std::int64_t kMaxAxisValues = 1'000'000;

std::string where(std::string_view origin, const toml::node& n) {
  return fmt::format("{}:{}:{}", origin, n.source().begin.line, n.source().begin.column);
}

[[noreturn]] void fail(std::string_view origin, const toml::node& n, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: {}", where(origin, n), what));
}

double finite_number(std::string_view origin, const toml::node& n, std::string_view what) {
  const std::optional<double> v = n.value<double>();
  if (!n.is_number() || !v || !std::isfinite(*v)) {
    fail(origin, n, fmt::format("{}: expected a finite number", what));
  }
  return *v;
}

/// n values from a to b, equally spaced (linear) or equally spaced in log (log), endpoints
/// exact.
std::vector<double> spaced(std::string_view origin, const toml::node& n, std::string_view kind,
                           bool log) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 3) {
    fail(origin, n, fmt::format("{} = [first, last, count] expected", kind));
  }
  const double first = finite_number(origin, *a->get(0), fmt::format("{}: first", kind));
  const double last = finite_number(origin, *a->get(1), fmt::format("{}: last", kind));
  const std::optional<std::int64_t> count = a->get(2)->value<std::int64_t>();
  if (!a->get(2)->is_integer() || !count || *count < 1 || *count > kMaxAxisValues) {
    fail(origin, *a->get(2), fmt::format("{}: count must be an integer in [1, {}]", kind,
                                         kMaxAxisValues));
  }
  if (log && !(first > 0 && last > 0)) {
    fail(origin, n, fmt::format("{}: first and last must be > 0", kind));
  }
  std::vector<double> v(static_cast<std::size_t>(*count));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double s = v.size() == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(v.size() - 1);
    v[i] = log ? std::exp(std::log(first) + s * (std::log(last) - std::log(first)))
               : first + s * (last - first);
  }
  v.front() = first;
  if (v.size() > 1) v.back() = last;
  return v;
}

std::vector<double> axis_values(std::string_view origin, const toml::node& n) {
  if (const toml::array* a = n.as_array()) {
    if (a->empty()) fail(origin, n, "values: the list is empty");
    std::vector<double> v;
    for (const toml::node& e : *a) v.push_back(finite_number(origin, e, "values"));
    return v;
  }
  if (const toml::table* t = n.as_table()) {
    if (t->size() != 1) fail(origin, n, "values: give one of linspace, logspace or a list");
    const auto entry = t->begin();  // kept alive: its pair refers into it
    const std::string_view kind = entry->first.str();
    const toml::node& node = entry->second;
    if (kind == "linspace") return spaced(origin, node, "linspace", false);
    if (kind == "logspace") return spaced(origin, node, "logspace", true);
    fail(origin, node, fmt::format("values: unknown key '{}' (linspace, logspace)", kind));
  }
  fail(origin, n, "values: expected a list of numbers, { linspace = [a, b, n] } or "
                  "{ logspace = [a, b, n] }");
}

std::vector<std::string> split_key(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot == std::string_view::npos ? key.npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

/// One part of a dotted key: a name and the array indices after it ("A[1][0]").
struct KeyPart {
  std::string name;
  std::vector<std::size_t> indices;
};

std::optional<KeyPart> key_part(const std::string& part) {
  KeyPart k;
  const std::size_t bracket = part.find('[');
  k.name = part.substr(0, bracket);
  if (k.name.empty()) return std::nullopt;
  std::size_t i = bracket;
  while (i != std::string::npos && i < part.size()) {
    const std::size_t close = part.find(']', i);
    if (part[i] != '[' || close == std::string::npos || close == i + 1) return std::nullopt;
    std::size_t index = 0;
    for (std::size_t c = i + 1; c < close; ++c) {
      if (part[c] < '0' || part[c] > '9' || index > 1'000'000) return std::nullopt;
      index = 10 * index + static_cast<std::size_t>(part[c] - '0');
    }
    k.indices.push_back(index);
    i = close + 1;
  }
  return k;
}

/// Where a number of the file is: under `name` of `table`, or at `position` of `array`.
struct NumberSlot {
  toml::table* table = nullptr;
  std::string name;
  toml::array* array = nullptr;
  std::size_t position = 0;
  toml::node* leaf = nullptr;  // nullptr: the key names no number
};

/// The number a dotted key names in `root`: "controller.K_m", or with array indices
/// "system.A[1][0]" (row 1, column 0) and "system.delay[0].nominal".
NumberSlot find_number(toml::table& root, std::string_view key) {
  const std::vector<std::string> parts = split_key(key);
  toml::table* t = &root;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::optional<KeyPart> part = key_part(parts[p]);
    if (!part) return {};
    NumberSlot slot;
    slot.table = t;
    slot.name = part->name;
    toml::node* n = t->get(part->name);
    for (const std::size_t i : part->indices) {
      toml::array* a = n != nullptr ? n->as_array() : nullptr;
      if (a == nullptr || i >= a->size()) return {};
      slot.table = nullptr;
      slot.array = a;
      slot.position = i;
      n = a->get(i);
    }
    if (n == nullptr) return {};
    if (p + 1 == parts.size()) {
      if (!n->is_number()) return {};
      slot.leaf = n;
      return slot;
    }
    t = n->as_table();
    if (t == nullptr) return {};
  }
  return {};
}

/// Sets the number at `slot`; an integer stays an integer where the value is one (orders).
void set_number(const NumberSlot& slot, double v) {
  const bool integer = slot.leaf->is_integer() && v == std::round(v) && std::abs(v) < 9e15;
  if (slot.array != nullptr) {
    const auto at = slot.array->cbegin() + static_cast<std::ptrdiff_t>(slot.position);
    if (integer) {
      slot.array->replace(at, static_cast<std::int64_t>(v));
    } else {
      slot.array->replace(at, v);
    }
  } else if (integer) {
    slot.table->insert_or_assign(slot.name, static_cast<std::int64_t>(v));
  } else {
    slot.table->insert_or_assign(slot.name, v);
  }
}

toml::table parse_toml(std::string_view text, std::string_view origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}:{}:{}: {}", origin, e.source().begin.line,
                                            e.source().begin.column, e.description()));
  }
}

/// The keys an axis sets: `key = "a.b"` or `keys = ["a.b", "c.d"]` (each a number of the
/// file, none set by an earlier axis or twice).
std::vector<std::string> axis_keys(std::string_view origin, toml::table& root, const toml::table& t,
                                   const toml::node& a, const std::vector<Axis>& earlier) {
  const toml::node* key = t.get("key");
  const toml::node* keys = t.get("keys");
  if ((key == nullptr) == (keys == nullptr)) {
    fail(origin, a, "sweep.axis: needs key = \"table.name\" or keys = [\"table.a\", \"table.b\"] "
                    "(one of them)");
  }
  std::vector<std::pair<std::string, const toml::node*>> named;
  if (key != nullptr) {
    if (!key->is_string()) fail(origin, *key, "sweep.axis.key: expected a string");
    named.emplace_back(*key->value<std::string>(), key);
  } else {
    const toml::array* list = keys->as_array();
    if (list == nullptr || list->empty()) {
      fail(origin, *keys, "sweep.axis.keys: expected a non-empty list of strings");
    }
    for (const toml::node& k : *list) {
      if (!k.is_string()) fail(origin, k, "sweep.axis.keys: expected a string");
      named.emplace_back(*k.value<std::string>(), &k);
    }
  }
  std::vector<std::string> out;
  for (const auto& [name, node] : named) {
    if (name.rfind("sweep.", 0) == 0 || find_number(root, name).leaf == nullptr) {
      fail(origin, *node, fmt::format("sweep.axis: '{}' names no number of the problem file", name));
    }
    bool twice = std::find(out.begin(), out.end(), name) != out.end();
    for (const Axis& other : earlier) {
      twice = twice || std::find(other.keys.begin(), other.keys.end(), name) != other.keys.end();
    }
    if (twice) fail(origin, *node, fmt::format("sweep.axis: '{}' is set twice", name));
    out.push_back(name);
  }
  return out;
}

Axis parse_axis(std::string_view origin, toml::table& root, const toml::node& a,
                const std::vector<Axis>& earlier) {
  const toml::table* t = a.as_table();
  if (t == nullptr) fail(origin, a, "sweep.axis: expected [[sweep.axis]] tables");
  for (const auto& [k, node] : *t) {
    if (k.str() != "key" && k.str() != "keys" && k.str() != "values") {
      fail(origin, node, fmt::format("unknown key 'sweep.axis.{}' (key, keys, values)", k.str()));
    }
  }
  const toml::node* values = t->get("values");
  if (values == nullptr) fail(origin, a, "sweep.axis: needs values");
  Axis axis;
  axis.keys = axis_keys(origin, root, *t, a, earlier);
  for (std::size_t i = 0; i < axis.keys.size(); ++i) {
    axis.key += (i > 0 ? " = " : "") + axis.keys[i];
  }
  axis.values = axis_values(origin, *values);
  return axis;
}

/// mark = [[x, y], ...]: points with one finite coordinate per axis.
std::vector<std::vector<double>> parse_marks(std::string_view origin, const toml::node& n,
                                             std::size_t axes) {
  const toml::array* list = n.as_array();
  if (list == nullptr) fail(origin, n, "sweep.mark: expected a list of points, [[x, y], ...]");
  std::vector<std::vector<double>> marks;
  for (const toml::node& p : *list) {
    const toml::array* c = p.as_array();
    if (c == nullptr || c->size() != axes) {
      fail(origin, p, fmt::format("sweep.mark: each point needs {} coordinate{} (one per axis)",
                                  axes, axes == 1 ? "" : "s"));
    }
    std::vector<double> point;
    for (const toml::node& x : *c) point.push_back(finite_number(origin, x, "sweep.mark"));
    marks.push_back(std::move(point));
  }
  return marks;
}

}  // namespace

std::string_view to_string(Command c) {
  switch (c) {
    case Command::kTeleopMaxDelay: return "teleop max-delay";
    case Command::kTeleopDoa: return "teleop doa";
    case Command::kDelay: return "delay";
    case Command::kPlace: return "place";
  }
  return "?";
}

std::size_t SweepSpec::num_points() const {
  std::size_t n = 1;
  for (const Axis& a : axes) n *= a.values.size();
  return n;
}

std::vector<double> SweepSpec::coordinates(std::size_t index) const {
  std::vector<double> c(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const std::size_t size = axes[a].values.size();
    c[a] = axes[a].values[index % size];
    index /= size;
  }
  return c;
}

SweepSpec parse_sweep(std::string_view toml_text, std::string_view origin) {
  toml::table root = parse_toml(toml_text, origin);
  SweepSpec spec;
  spec.origin = std::string(origin);
  toml::node* sweep_node = root.get("sweep");
  if (sweep_node == nullptr || !sweep_node->is_table()) {
    throw std::invalid_argument(
        fmt::format("{}: no [sweep] table (see docs/sweep.md for its keys)", origin));
  }
  const toml::table& s = *sweep_node->as_table();
  for (const auto& [k, node] : s) {
    static constexpr std::string_view kKeys[] = {"command", "axis", "tol", "delay", "verdict",
                                                 "mark"};
    if (std::find(std::begin(kKeys), std::end(kKeys), k.str()) == std::end(kKeys)) {
      fail(origin, node, fmt::format("unknown key 'sweep.{}' (the keys of [sweep] are command, "
                                     "axis, tol, delay, verdict, mark)", k.str()));
    }
  }
  const toml::node* command = s.get("command");
  if (command == nullptr) {
    throw std::invalid_argument(fmt::format("{}: [sweep] needs command = \"teleop max-delay\", "
                                            "\"teleop doa\", \"delay\" or \"place\"", origin));
  }
  const std::optional<std::string> name = command->value<std::string>();
  if (name == "teleop max-delay") {
    spec.command = Command::kTeleopMaxDelay;
  } else if (name == "teleop doa") {
    spec.command = Command::kTeleopDoa;
  } else if (name == "delay") {
    spec.command = Command::kDelay;
  } else if (name == "place") {
    spec.command = Command::kPlace;
  } else {
    fail(origin, *command,
         "sweep.command: expected \"teleop max-delay\", \"teleop doa\", \"delay\" or "
         "\"place\"");
  }
  if (const toml::node* t = s.get("tol")) {
    spec.tolerance = finite_number(origin, *t, "sweep.tol");
    if (!(spec.tolerance > 0)) fail(origin, *t, "sweep.tol: must be > 0");
    if (spec.command != Command::kTeleopMaxDelay) fail(origin, *t, "sweep.tol: only for teleop max-delay");
  }
  if (const toml::node* d = s.get("delay")) {
    spec.delay = finite_number(origin, *d, "sweep.delay");
    if (!(spec.delay > 0)) fail(origin, *d, "sweep.delay: must be > 0");
    if (spec.command != Command::kTeleopDoa) fail(origin, *d, "sweep.delay: only for teleop doa");
  }
  if (const toml::node* v = s.get("verdict")) {
    const std::optional<std::string> verdict = v->value<std::string>();
    if (verdict != "proved" && verdict != "numeric") {
      fail(origin, *v, "sweep.verdict: expected \"proved\" or \"numeric\"");
    }
    spec.numeric_verdict = verdict == "numeric";
    if (spec.command == Command::kDelay) {
      fail(origin, *v, "sweep.verdict: only for the teleop commands and place");
    }
  }
  const toml::node* axes = s.get("axis");
  const toml::array* list = axes != nullptr ? axes->as_array() : nullptr;
  if (list == nullptr || list->empty()) {
    throw std::invalid_argument(fmt::format(
        "{}: [sweep] needs at least one [[sweep.axis]] table with key and values", origin));
  }
  std::size_t points = 1;
  for (const toml::node& a : *list) {
    Axis axis = parse_axis(origin, root, a, spec.axes);
    points *= axis.values.size();
    if (points > kMaxPoints) {
      fail(origin, a, fmt::format("the sweep has more than {} points", kMaxPoints));
    }
    spec.axes.push_back(std::move(axis));
  }
  if (const toml::node* m = s.get("mark")) spec.marks = parse_marks(origin, *m, spec.axes.size());
  root.erase("sweep");
  std::ostringstream text;
  text << root;
  spec.base_text = text.str();
  return spec;
}

SweepSpec load_sweep(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(fmt::format("{}: is a directory, not a sweep file", path.string()));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open for reading", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_sweep(text.str(), path.string());
}

std::string point_problem_text(const SweepSpec& spec, const std::vector<double>& coordinates) {
  toml::table root = parse_toml(spec.base_text, spec.origin);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    for (const std::string& key : spec.axes[a].keys) set_number(find_number(root, key), coordinates[a]);
  }
  std::ostringstream text;
  text << root;
  return text.str();
}

}  // namespace delaylmi::sweep
