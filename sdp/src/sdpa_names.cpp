// The solver's messages in SDPA's naming (sdpa_io.hpp: swap_primal_dual_names).
#include <array>
#include <cctype>
#include <string>
#include <string_view>

#include <sdp/sdpa_io.hpp>

namespace delaylmi::sdp {
namespace {

bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

struct Swap {
  std::string_view from, to;
  bool whole_word;  // the word must not continue with a letter ("duality" is no "dual")
};

}  // namespace

std::string swap_primal_dual_names(std::string_view message) {
  static constexpr std::array<Swap, 8> kSwaps{{
      {"primal", "dual", true},
      {"dual", "primal", true},
      {"Primal", "Dual", true},
      {"Dual", "Primal", true},
      {"PRIMAL", "DUAL", true},
      {"DUAL", "PRIMAL", true},
      {"(P)", "(D)", false},
      {"(D)", "(P)", false},
  }};
  std::string out;
  out.reserve(message.size() + 16);
  std::size_t i = 0;
  while (i < message.size()) {
    bool swapped = false;
    if (i == 0 || !is_letter(message[i - 1])) {
      for (const Swap& s : kSwaps) {
        if (message.substr(i, s.from.size()) != s.from) continue;
        const std::size_t end = i + s.from.size();
        if (s.whole_word && end < message.size() && is_letter(message[end])) continue;
        out += s.to;
        i = end;
        swapped = true;
        break;
      }
    }
    if (!swapped) out += message[i++];
  }
  return out;
}

}  // namespace delaylmi::sdp
