// `delaylmi reproduce`: the README's main job. One table, published vs computed.
#include <algorithm>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "reproduce_rows.hpp"

namespace delaylmi::cli {
namespace {

using RowProducer = std::function<std::vector<ReproRow>(const ReproOptions&)>;

// Each analysis area adds its producer here.
std::vector<std::pair<std::string, RowProducer>> producers() {
  return {
      {"teleop", teleop_rows},
      {"sdplib", sdplib_rows},
      {"receptance", receptance_rows},
      {"placement", placement_rows},
      {"statespace", statespace_rows},
  };
}

void print_table(const std::vector<ReproRow>& rows) {
  std::size_t wg = 5, wq = 8, wp = 9, wc = 8, ws = 6;
  for (const auto& r : rows) {
    wg = std::max(wg, r.group.size());
    wq = std::max(wq, r.quantity.size());
    wp = std::max(wp, r.published.size());
    wc = std::max(wc, r.computed.size());
    ws = std::max(ws, r.status.size());
  }
  fmt::print("{:<{}}  {:<{}}  {:>{}}  {:>{}}  {:<{}}  {:>9}  {}\n", "group", wg, "quantity", wq,
             "published", wp, "computed", wc, "status", ws, "time [s]", "note");
  fmt::print("{}\n", std::string(wg + wq + wp + wc + ws + 9 + 14, '-'));
  for (const auto& r : rows) {
    fmt::print("{:<{}}  {:<{}}  {:>{}}  {:>{}}  {:<{}}  {:>9.3f}  {}\n", r.group, wg, r.quantity,
               wq, r.published, wp, r.computed, wc, r.status, ws, r.seconds, r.note);
  }
}

}  // namespace

void register_reproduce(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "reproduce", "Reproduce the published numbers (the main job): published vs computed");
  struct Options {
    std::string json;
    std::vector<std::string> only;
    bool quick = false;
  };
  auto opts = std::make_shared<Options>();
  add_json_option(cmd, opts->json, "the table");
  std::vector<std::string> groups;
  for (const auto& [name, produce] : producers()) groups.push_back(name);
  cmd->add_option("--only", opts->only, "Run only these groups (e.g. sdplib)")
      ->check(CLI::IsMember(groups));
  cmd->add_flag("--quick", opts->quick, "A smaller, faster set (smoke test)");
  cmd->callback([opts] {
    ReproOptions ro;
    ro.quick = opts->quick;
    std::vector<ReproRow> rows;
    for (const auto& [name, produce] : producers()) {
      if (!opts->only.empty() &&
          std::find(opts->only.begin(), opts->only.end(), name) == opts->only.end()) {
        continue;
      }
      auto part = produce(ro);
      rows.insert(rows.end(), part.begin(), part.end());
    }
    print_table(rows);
    const auto failed = std::count_if(rows.begin(), rows.end(), [](const ReproRow& r) {
      return r.status == "failed";
    });
    if (!opts->json.empty()) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& r : rows) {
        j.push_back({{"group", r.group},
                     {"quantity", r.quantity},
                     {"published", r.published},
                     {"computed", r.computed},
                     {"status", r.status},
                     {"seconds", r.seconds},
                     {"note", r.note}});
      }
      write_json(opts->json, j);
    }
    if (failed > 0) {
      fmt::print("{} row(s) failed\n", failed);
      throw CLI::RuntimeError(kExitFailure);
    }
  });
}

}  // namespace delaylmi::cli
