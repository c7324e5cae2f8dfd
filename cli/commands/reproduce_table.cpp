#include "commands/reproduce_table.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace delaylmi::cli {
namespace {

namespace rp = reproduce;

constexpr std::size_t kGap = 2;          // spaces between columns
constexpr std::size_t kTimeWidth = 8;    // "time [s]"
constexpr std::size_t kMinValue = 14;    // a column's width when the line is too narrow
constexpr std::string_view kIndent = "    ";

std::string pad_right(std::string_view s, std::size_t width) {
  const std::size_t w = display_width(s);
  return std::string(s) + std::string(w < width ? width - w : 0, ' ');
}

std::string pad_left(std::string_view s, std::size_t width) {
  const std::size_t w = display_width(s);
  return std::string(w < width ? width - w : 0, ' ') + std::string(s);
}

// `text` after `first` on the first line and `next` on the others, broken at spaces so that no
// line is wider than kTableColumns (a single word wider than that keeps its own line).
std::string wrap(std::string_view text, const std::string& first, const std::string& next) {
  std::string out = first;
  std::size_t width = display_width(first);
  bool line_empty = true;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(' ', at), text.size());
    const std::string_view word = text.substr(at, end - at);
    at = end + 1;
    if (word.empty()) continue;
    const std::size_t w = display_width(word);
    if (!line_empty && width + 1 + w > kTableColumns) {
      out += "\n" + next;
      width = display_width(next);
      line_empty = true;
    }
    if (!line_empty) {
      out += ' ';
      ++width;
    }
    out += word;
    width += w;
    line_empty = false;
  }
  return out + "\n";
}

std::string summary(const GroupRows& g) {
  const rp::Tally t = rp::tally(g.rows);
  std::string s = fmt::format("{}: {} ok, {} differs, {} not reproducible", g.name, t.ok,
                              t.differs, t.not_reproducible);
  if (t.not_compared > 0) s += fmt::format(", {} not compared", t.not_compared);
  return s + fmt::format(", {} failed\n", t.failed);
}

}  // namespace

std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string format_table(const std::vector<GroupRows>& groups) {
  std::size_t wg = display_width("group");
  std::size_t ws = display_width("status");
  for (const auto& g : groups) {
    for (const auto& r : g.rows) {
      wg = std::max(wg, display_width(r.group));
      ws = std::max(ws, display_width(rp::to_string(r.status)));
    }
  }
  // quantity + published + computed share what group, status and time leave of the line; the
  // split is the one that prints the most rows on one line (of those, the narrowest quantity
  // and published columns: the computed column takes the rest).
  const std::size_t fixed = wg + ws + kTimeWidth + 5 * kGap;
  const std::size_t middle = kTableColumns > fixed ? kTableColumns - fixed : 3 * kMinValue;
  const std::size_t min_q = display_width("quantity");
  const std::size_t min_p = display_width("published");
  const std::size_t min_c = display_width("computed");
  std::size_t wq = min_q, wp = min_p, wc = min_c;
  long best = -1;
  for (std::size_t q = min_q; q + min_p + min_c + 2 * kGap <= middle; ++q) {
    for (std::size_t p = min_p; q + p + min_c + 2 * kGap <= middle; ++p) {
      const std::size_t c = middle - q - p - 2 * kGap;
      long n = 0;
      for (const auto& g : groups) {
        for (const auto& r : g.rows) {
          n += display_width(r.quantity) <= q && display_width(r.published) <= p &&
               display_width(r.computed) <= c;
        }
      }
      if (n > best) {
        best = n;
        wq = q;
        wp = p;
        wc = c;
      }
    }
  }
  const std::string gap(kGap, ' ');

  std::string out = pad_right("group", wg) + gap + pad_right("quantity", wq) + gap +
                    pad_left("published", wp) + gap + pad_left("computed", wc) + gap +
                    pad_right("status", ws) + gap + pad_left("time [s]", kTimeWidth) + "\n";
  out += std::string(wg + wq + wp + wc + ws + kTimeWidth + 5 * kGap, '-') + "\n";
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const GroupRows& g = groups[i];
    if (i > 0) out += "\n";
    for (const rp::Row& r : g.rows) {
      const std::string status = pad_right(rp::to_string(r.status), ws);
      const std::string time = fmt::format("{:>{}.3f}", r.seconds, kTimeWidth);
      const bool inline_values = display_width(r.quantity) <= wq &&
                                 display_width(r.published) <= wp &&
                                 display_width(r.computed) <= wc;
      if (inline_values) {
        out += pad_right(r.group, wg) + gap + pad_right(r.quantity, wq) + gap +
               pad_left(r.published, wp) + gap + pad_left(r.computed, wc) + gap + status + gap +
               time + "\n";
        continue;
      }
      // The values on their own lines, the quantity across the three middle columns.
      const std::string head = pad_right(r.group, wg) + gap;
      if (display_width(r.quantity) <= middle) {
        out += head + pad_right(r.quantity, middle) + gap + status + gap + time + "\n";
      } else {
        out += head + pad_right("", middle) + gap + status + gap + time + "\n";
        out += wrap(r.quantity, std::string(kIndent) + "quantity   ",
                    std::string(kIndent) + std::string(11, ' '));
      }
      out += wrap(r.published, std::string(kIndent) + "published  ",
                  std::string(kIndent) + std::string(11, ' '));
      out += wrap(r.computed, std::string(kIndent) + "computed   ",
                  std::string(kIndent) + std::string(11, ' '));
    }
    out += summary(g);
  }
  return out;
}

std::string format_listing(const std::vector<GroupRows>& groups) {
  std::string out = "Notes\n";
  const std::string next = std::string(kIndent) + std::string(8, ' ');
  for (const auto& g : groups) {
    for (const rp::Row& r : g.rows) {
      out += wrap(r.group + ": " + r.quantity, "", std::string(kIndent));
      out += wrap(rp::status_label(r), std::string(kIndent) + "status  ", next);
      if (!r.note.empty()) out += wrap(r.note, std::string(kIndent) + "note    ", next);
    }
  }
  return out;
}

}  // namespace delaylmi::cli
