// The `delay` group of `delaylmi reproduce`: the two benchmark systems of linear delay systems
// (problems/delay_system): exact delay margin and stability interval, and the certified max
// delay of the Jensen and Wirtinger orders of the Bessel–Legendre hierarchy (docs/delay-systems.md).
#include <fmt/format.h>

#include <problems/delay_system/benchmark_rows.hpp>

#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {

std::vector<Row> delay_rows(const Options& /*options*/) {
  namespace ds = problems::delay_system;
  std::vector<Row> rows;
  for (const ds::BenchmarkRow& b : ds::delay_benchmark_rows()) {
    Row r;
    r.group = "delay " + b.system;
    r.quantity = b.quantity;
    r.published = b.published;
    r.computed = b.status == ds::RowStatus::kFailed ? "-" : fmt::format("{:.6g}", b.computed);
    switch (b.status) {
      case ds::RowStatus::kOk: r.status = Status::kOk; break;
      case ds::RowStatus::kDiffers: r.status = Status::kDiffers; break;
      case ds::RowStatus::kFailed: r.status = Status::kFailed; break;
    }
    r.seconds = b.seconds;
    r.note = b.note;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace delaylmi::reproduce
