#pragma once
// NLopt is opened with dlopen on first use (nlopt_on_demand.cpp): why it could not be.
#include <string>

namespace delaylmi::analysis::nlp::detail {

/// Empty when NLopt is loaded (loads it on the first call); otherwise the reason, for the user.
const std::string& nlopt_load_error();

}  // namespace delaylmi::analysis::nlp::detail
