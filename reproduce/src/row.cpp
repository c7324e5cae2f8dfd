#include "reproduce/row.hpp"

#include "reproduce/groups.hpp"

namespace delaylmi::reproduce {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kDiffers:
      return "differs";
    case Status::kFailed:
      return "failed";
    case Status::kNotReproducible:
      return "not reproducible";
    case Status::kNotCompared:
      return "not compared";
  }
  return "failed";
}

std::string status_label(const Row& row) {
  std::string out(to_string(row.status));
  if (!row.reason.empty()) out += " " + row.reason;
  return out;
}

Tally tally(const std::vector<Row>& rows) {
  Tally t;
  for (const Row& r : rows) {
    switch (r.status) {
      case Status::kOk:
        ++t.ok;
        break;
      case Status::kDiffers:
        ++t.differs;
        break;
      case Status::kFailed:
        ++t.failed;
        break;
      case Status::kNotReproducible:
        ++t.not_reproducible;
        break;
      case Status::kNotCompared:
        ++t.not_compared;
        break;
    }
  }
  return t;
}

const std::vector<Group>& groups() {
  // Each analysis area adds its producer here.
  static const std::vector<Group> all = {
      {"teleop", teleop_rows},
      {"sdplib", sdplib_rows},
      {"receptance", receptance_rows},
      {"placement", placement_rows},
      {"statespace", statespace_rows},
      {"delay", delay_rows},
  };
  return all;
}

}  // namespace delaylmi::reproduce
