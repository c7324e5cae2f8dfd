// The CSV results file of a sweep: header, rows, reading back (sweep/runner.hpp).
#include <sweep/runner.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

namespace delaylmi::sweep {
namespace {

std::string number(double v) { return fmt::format("{:.17g}", v); }

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' || c == '\r' ? ' ' : c;
  }
  q += '"';
  return q;
}

/// Splits one CSV line (fields quoted with "" for a quote); nullopt if a quote is unbalanced.
std::optional<std::vector<std::string>> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  if (in_quotes) return std::nullopt;
  return out;
}

std::optional<double> parse_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ',';
    s += quoted(v[i]);
  }
  return s;
}

}  // namespace

std::vector<std::string> csv_header(const SweepSpec& spec) {
  std::vector<std::string> h = {"index"};
  for (const Axis& a : spec.axes) h.push_back(a.key);
  h.emplace_back("status");
  h.emplace_back("certificate");
  for (const std::string& c : value_columns(spec.command)) h.push_back(c);
  for (const char* c : {"sdps", "seconds", "error"}) h.emplace_back(c);
  return h;
}

std::string csv_header_line(const SweepSpec& spec) { return join(csv_header(spec)); }

std::string csv_row(const PointResult& r) {
  std::vector<std::string> f = {std::to_string(r.index)};
  for (const double c : r.coordinates) f.push_back(number(c));
  f.emplace_back(to_string(r.status));
  f.push_back(r.certificate);
  for (const auto& v : r.values) f.push_back(v ? number(*v) : "");
  f.push_back(std::to_string(r.sdps));
  f.push_back(fmt::format("{:.3f}", r.seconds));
  f.push_back(r.error);
  return join(f);
}

std::optional<PointResult> parse_row(const SweepSpec& spec, const std::string& line,
                                     std::string* why) {
  const auto no = [&](std::string reason) -> std::optional<PointResult> {
    if (why != nullptr) *why = std::move(reason);
    return std::nullopt;
  };
  const std::size_t naxes = spec.axes.size();
  const std::size_t nvalues = value_columns(spec.command).size();
  const std::size_t nfields = csv_header(spec).size();
  const auto f = fields(line);
  if (!f || f->size() != nfields) return no(fmt::format("expected {} fields", nfields));
  PointResult r;
  const std::optional<double> index = parse_double((*f)[0]);
  if (!index || *index < 0 || *index != std::floor(*index) ||
      *index >= static_cast<double>(spec.num_points())) {
    return no("index out of range");
  }
  r.index = static_cast<std::size_t>(*index);
  for (std::size_t a = 0; a < naxes; ++a) {
    const auto c = parse_double((*f)[1 + a]);
    if (!c) return no(fmt::format("'{}' is not a number", (*f)[1 + a]));
    r.coordinates.push_back(*c);
  }
  if (r.coordinates != spec.coordinates(r.index)) {
    return no(fmt::format("point {} has other coordinates than this sweep's", r.index));
  }
  const auto status = point_status_from_string((*f)[1 + naxes]);
  if (!status) return no(fmt::format("unknown status '{}'", (*f)[1 + naxes]));
  r.status = *status;
  r.certificate = (*f)[2 + naxes];
  for (std::size_t v = 0; v < nvalues; ++v) r.values.push_back(parse_double((*f)[3 + naxes + v]));
  r.sdps = static_cast<int>(parse_double((*f)[3 + naxes + nvalues]).value_or(0));
  r.seconds = parse_double((*f)[4 + naxes + nvalues]).value_or(0);
  r.error = (*f)[5 + naxes + nvalues];
  return r;
}

std::vector<PointResult> read_results(const SweepSpec& spec, const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open for reading", path.string()));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> lines;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = text.find('\n', pos);
    lines.push_back(text.substr(pos, end == std::string::npos ? end : end - pos));
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  if (lines.empty() || lines[0] != csv_header_line(spec)) {
    throw std::invalid_argument(fmt::format(
        "{}: not the results file of this sweep (its first line must be '{}'); choose another "
        "--out or remove it",
        path.string(), csv_header_line(spec)));
  }
  // A last row without its line break was cut off by a crash: it is not read (run_sweep
  // removes it from the file), and its point is computed again.
  if (lines.size() > 1 && !text.empty() && text.back() != '\n') lines.pop_back();
  std::vector<PointResult> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    std::string why;
    std::optional<PointResult> r = parse_row(spec, lines[k], &why);
    if (!r) {
      throw std::invalid_argument(fmt::format("{}:{}: {} (the results file is damaged)",
                                              path.string(), k + 1, why));
    }
    rows.push_back(std::move(*r));
  }
  return rows;
}

}  // namespace delaylmi::sweep
