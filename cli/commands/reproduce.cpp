// `delaylmi reproduce`: the README's main job. One table, published vs computed; the rows are
// computed by the reproduce library (reproduce/), this file prints them.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <reproduce/groups.hpp>

#include "commands/commands.hpp"
#include "commands/json_file.hpp"
#include "commands/reproduce_table.hpp"
#include "commands/run_command.hpp"

namespace delaylmi::cli {
namespace {

namespace rp = reproduce;

nlohmann::json rows_json(const std::vector<GroupRows>& groups) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& g : groups) {
    for (const auto& r : g.rows) {
      j.push_back({{"group", r.group},
                   {"quantity", r.quantity},
                   {"published", r.published},
                   {"computed", r.computed},
                   {"status", rp::status_label(r)},
                   {"seconds", r.seconds},
                   {"note", r.note}});
    }
  }
  return j;
}

}  // namespace

void register_reproduce(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "reproduce", "Reproduce the published numbers (the main job): published vs computed");
  struct Options {
    std::string json;
    std::vector<std::string> only;
    bool quick = false;
    bool verbose = false;
  };
  auto opts = std::make_shared<Options>();
  add_json_option(cmd, opts->json, "the table (with each row's note)");
  std::vector<std::string> names;
  for (const auto& g : rp::groups()) names.push_back(g.name);
  cmd->add_option("--only", opts->only, "Run only these groups (e.g. sdplib)")
      ->check(CLI::IsMember(names));
  cmd->add_flag("--quick", opts->quick, "A smaller, faster set (smoke test)");
  cmd->add_flag("--verbose", opts->verbose,
                "After the table, list each row's status with its reason and its note");
  cmd->callback([opts] {
    run_command("reproduce", opts->json, [&](nlohmann::json& out) {
      rp::Options ro;
      ro.quick = opts->quick;
      std::vector<GroupRows> groups;
      for (const auto& g : rp::groups()) {
        if (!opts->only.empty() &&
            std::find(opts->only.begin(), opts->only.end(), g.name) == opts->only.end()) {
          continue;
        }
        groups.push_back({g.name, g.rows(ro)});
      }
      fmt::print("{}", format_table(groups));
      if (opts->verbose) fmt::print("\n{}", format_listing(groups));
      int failed = 0;
      for (const auto& g : groups) failed += rp::tally(g.rows).failed;
      if (!opts->json.empty()) out = rows_json(groups);
      if (failed > 0) {
        fmt::print("{} row(s) failed\n", failed);
        return static_cast<int>(kExitFailure);
      }
      return static_cast<int>(kExitOk);
    });
  });
}

}  // namespace delaylmi::cli
