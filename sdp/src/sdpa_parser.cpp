// The SDPA sparse format reader: text to a validated Problem (sdp/sdpa_io.hpp).
#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include <sdp/sdpa_io.hpp>
#include <sdp/status.hpp>


// SDPA sparse format (Fujisawa, Kojima, Nakata, "SDPA User's Manual"; the SDPLIB 1.2 files,
// Borchers 1999). After optional comment lines starting with '"' or '*':
//   m                       number of constraint matrices F_1..F_m
//   nblocks                 number of diagonal blocks
//   s_1 ... s_nblocks       block sizes; s < 0 is a diagonal (LP) block of size |s|
//   c_1 ... c_m             objective of SDPA-P
//   matno blkno i j value   one entry per line, 1-based; matno 0 is F_0; (i, j) and (j, i)
//                           name the same entry of the symmetric F_matno
// Details, following SDPA and CSDP where they agree:
// * The punctuation `{ } ( ) ,` counts as blank, and so does '\r' (CRLF files); a UTF-8 byte
//   order mark is skipped. Line numbers count '\n'.
// * m, nblocks and the block sizes may share or wrap lines. Text after a count that starts
//   with '=' or a letter is an annotation running to the end of its line ("3 = mDIM").
//   Nothing else may follow the last block size on its line.
// * c may wrap, but only at whole lines: its m-th number must end its line. This is what
//   catches a c that is too short, since otherwise the entries would be read as c.
// * Each entry is one line of exactly five fields. Comments may only precede m.
// * Numbers may carry a '+' sign and a Fortran exponent (1.5D+02); NaN, Inf and values
//   outside the range of a double are rejected. Counts and indices are plain integers.
// * Limits that keep memory bounded on hostile input: Σ|s_k| ≤ 10^7 and m ≤ 10^7 (checked
//   before anything is sized from them); read_sdpa() reads at most 1 GiB of (decompressed)
//   text. Every allocation is proportional to the input actually read.


namespace delaylmi::sdp {
namespace {

/// Σ |s_k| over the declared blocks. A single dense block of this size would need 800 TB, so
/// anything above is a corrupt or hostile file; rejecting it early keeps memory bounded.
constexpr Index kMaxTotalDimension = 10'000'000;
/// m, for the same reason (each constraint costs a Schur row).
constexpr Index kMaxConstraints = 10'000'000;

constexpr bool is_blank(char c) {
  switch (c) {
    case ' ':
    case '\t':
    case '\r':
    case '\v':
    case '\f':
    case '{':
    case '}':
    case '(':
    case ')':
    case ',':
      return true;
    default:
      return false;
  }
}

constexpr bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

/// A token for an error message: quoted, at most 32 characters, non-printables escaped.
std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 32;
  std::string s = "'";
  for (std::size_t k = 0; k < token.size() && k < kMaxShown; ++k) {
    const auto c = static_cast<unsigned char>(token[k]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      s += fmt::format("\\x{:02x}", c);
    }
  }
  if (token.size() > kMaxShown) s += "...";
  s += "'";
  return s;
}

/// Parses a whole token as a decimal integer (an optional '+' is accepted). Sets `overflow`
/// when the token is an integer too large for long long.
std::optional<long long> to_integer(std::string_view token, bool& overflow) {
  // Fast path: 1 to 18 plain digits (every index of a real file), which cannot overflow.
  if (!token.empty() && token.size() <= 18) {
    long long fast = 0;
    bool digits = true;
    for (const char ch : token) {
      const auto d = static_cast<unsigned>(static_cast<unsigned char>(ch) - '0');
      if (d > 9) {
        digits = false;
        break;
      }
      fast = fast * 10 + static_cast<long long>(d);
    }
    if (digits) {
      overflow = false;
      return fast;
    }
  }
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  long long v = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, v);
  overflow = ec == std::errc::result_out_of_range && ptr == end;
  if (ec != std::errc{} || ptr != end) return std::nullopt;
  return v;
}

enum class NumberError { kNone, kNotANumber, kOutOfRange, kNotFinite };

/// Parses a whole token as a double; accepts a leading '+' and Fortran exponents (1.5D+02).
NumberError to_double(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
    token.remove_prefix(1);
  }
  std::string fortran;
  if (token.find_first_of("dD") != std::string_view::npos) {
    fortran.assign(token);
    std::replace_if(
        fortran.begin(), fortran.end(), [](char c) { return c == 'd' || c == 'D'; }, 'e');
    token = fortran;
  }
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) return NumberError::kOutOfRange;
  if (ec != std::errc{} || ptr != end) return NumberError::kNotANumber;
  if (!std::isfinite(value)) return NumberError::kNotFinite;
  return NumberError::kNone;
}

/// A description for a message: a string, or a callable that makes one (formatted only when an
/// error needs it, so the hot path formats nothing).
template <typename What>
std::string describe(const What& what) {
  if constexpr (std::is_invocable_v<const What&>) {
    return std::string(what());
  } else {
    return std::string(what);
  }
}

/// One entry as read, before the duplicate check. Indices are 0-based; row <= col.
struct RawEntry {
  Index matrix = 0;  // 0 is F_0
  Index block = 0;
  Index row = 0;
  Index col = 0;
  double value = 0;
  Index line = 0;
};

/// Reads the format in its order; each part is one method. Positions and counts are bounded
/// by the input, never by a declared count, so hostile counts cannot make it allocate.
class SdpaParser {
 public:
  SdpaParser(std::string_view text, const std::string& source) : text_(text), source_(source) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
  }

  Problem parse() {
    skip_comments();
    read_counts();
    read_block_sizes();
    read_c();
    read_entries();
    reject_duplicates();
    return build();
  }

 private:
  [[noreturn]] void fail(Index line, std::string_view what) const {
    throw InvalidInput(fmt::format("{}:{}: {}", source_, line, what));
  }

  /// Line number for "the input ends here" messages: the last line that exists.
  [[nodiscard]] Index last_line() const {
    const bool ends_with_newline = !text_.empty() && text_.back() == '\n';
    return std::max<Index>(1, ends_with_newline ? line_ - 1 : line_);
  }

  [[nodiscard]] bool at_end() const { return pos_ >= text_.size(); }

  /// Skips blanks (and newlines when `cross_lines`), then returns the next token, or an empty
  /// view at the end of the line (when not crossing) or of the input. token_line_ is its line.
  std::string_view next(bool cross_lines) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c)) {
        ++pos_;
      } else if (c == '\n' && cross_lines) {
        ++pos_;
        ++line_;
      } else {
        break;
      }
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    token_line_ = line_;
    return text_.substr(start, pos_ - start);
  }

  /// Moves past the next '\n' (or to the end of the input).
  void skip_line() {
    const std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) {
      pos_ = text_.size();
    } else {
      pos_ = nl + 1;
      ++line_;
    }
  }

  /// Leading blank lines and comment lines ('"' or '*' as the first non-blank character).
  void skip_comments() {
    while (!at_end()) {
      const std::size_t line_start = pos_;
      const std::string_view token = next(false);
      if (token.empty() && !at_end()) {  // blank line
        skip_line();
        continue;
      }
      if (!token.empty() && (token[0] == '"' || token[0] == '*')) {
        skip_line();
        continue;
      }
      pos_ = line_start;
      return;
    }
  }

  /// After a count: an annotation such as "= mDIM" runs to the end of the line.
  void skip_annotation() {
    const std::size_t save = pos_;
    const std::string_view token = next(false);
    if (!token.empty() && (token[0] == '=' || is_letter(token[0]))) {
      pos_ = text_.find('\n', pos_);
      if (pos_ == std::string_view::npos) pos_ = text_.size();
    } else {
      pos_ = save;
    }
  }

  /// Nothing but blanks may follow on the current line; consumes the newline.
  void expect_line_end(std::string_view after) {
    const std::string_view token = next(false);
    if (!token.empty()) {
      fail(token_line_, fmt::format("unexpected {} after {}", quoted(token), after));
    }
    skip_line();
  }

  /// The next token, which must exist; `what` describes it for the message.
  template <typename What>
  std::string_view require_token(const What& what) {
    const std::string_view token = next(true);
    if (token.empty()) {
      if (!seen_data_) {
        fail(last_line(),
             fmt::format("the input has no data: expected {} (an SDPA file starts with m, nblocks, "
                         "the block sizes and c)",
                         describe(what)));
      }
      fail(last_line(), fmt::format("the input ends early: expected {}", describe(what)));
    }
    seen_data_ = true;
    return token;
  }

  template <typename What>
  [[nodiscard]] long long require_integer(std::string_view token, const What& what) const {
    bool overflow = false;
    const std::optional<long long> v = to_integer(token, overflow);
    if (overflow) {
      fail(token_line_,
           fmt::format("{} is {}, too large for an integer", describe(what), quoted(token)));
    }
    if (!v) {
      fail(token_line_,
           fmt::format("{} is {}, not an integer (counts and indices are whole numbers)",
                       describe(what),
                       quoted(token)));
    }
    return *v;
  }

  void read_counts() {
    constexpr std::string_view kM = "m, the number of constraint matrices";
    const long long m = require_integer(require_token(kM), "m (the number of constraint matrices)");
    if (m < 0 || m > kMaxConstraints) {
      fail(token_line_,
           fmt::format("m = {} is out of range (m must be between 0 and {}, the reader's limit)",
                       m,
                       kMaxConstraints));
    }
    m_ = static_cast<Index>(m);
    skip_annotation();

    const long long nblocks =
        require_integer(require_token("nblocks, the number of blocks"), "nblocks");
    if (nblocks < 1 || nblocks > kMaxTotalDimension) {
      fail(token_line_,
           fmt::format(
               "nblocks = {} is out of range (at least 1 block, at most {} in total dimension)",
               nblocks,
               kMaxTotalDimension));
    }
    nblocks_ = static_cast<Index>(nblocks);
    skip_annotation();
  }

  void read_block_sizes() {
    // Never reserve from a declared count: a hostile count must not allocate.
    blocks_.reserve(std::min<std::size_t>(static_cast<std::size_t>(nblocks_), 1024));
    Index total = 0;
    for (Index k = 0; k < nblocks_; ++k) {
      const std::string_view token =
          require_token([&] { return fmt::format("the size of block {} of {}", k + 1, nblocks_); });
      const long long s =
          require_integer(token, [&] { return fmt::format("the size of block {}", k + 1); });
      if (s == 0) {
        fail(token_line_,
             fmt::format("block {} has size 0 (a size is n for an n×n symmetric block or −n for a "
                         "diagonal block of n entries)",
                         k + 1));
      }
      // |s| without overflow: s is a long long from from_chars, so −s may overflow only at
      // LLONG_MIN, which the first comparison excludes.
      const bool too_big = s < -kMaxTotalDimension || s > kMaxTotalDimension ||
                           std::abs(s) > kMaxTotalDimension - total;
      if (too_big) {
        fail(token_line_,
             fmt::format(
                 "block {} has size {}: the total dimension would exceed {} (the reader's limit)",
                 k + 1,
                 s,
                 kMaxTotalDimension));
      }
      total += static_cast<Index>(std::abs(s));
      blocks_.push_back(BlockSpec{s < 0 ? BlockKind::kDiagonal : BlockKind::kSymmetric,
                                  static_cast<Index>(std::abs(s))});
    }
    skip_annotation();
    expect_line_end(fmt::format("the block sizes (the file declares nblocks = {})", nblocks_));
  }

  void read_c() {
    if (m_ == 0) return;
    b_.reserve(std::min<std::size_t>(static_cast<std::size_t>(m_), 1 << 16));
    Index first_line = 0;
    Index on_first_line = 0;
    for (Index i = 0; i < m_; ++i) {
      const std::string_view token = require_token(
          [&] { return fmt::format("entry {} of c (c has m = {} entries)", i + 1, m_); });
      if (i == 0) first_line = token_line_;
      if (token_line_ == first_line) ++on_first_line;
      double c = 0;
      switch (to_double(token, c)) {
        case NumberError::kNone:
          break;
        case NumberError::kNotANumber:
          fail(token_line_, fmt::format("entry {} of c is {}, not a number", i + 1, quoted(token)));
        case NumberError::kOutOfRange:
          fail(token_line_,
               fmt::format(
                   "entry {} of c is {}, outside the range of a double", i + 1, quoted(token)));
        case NumberError::kNotFinite:
          fail(token_line_,
               fmt::format(
                   "entry {} of c is {} (NaN and Inf are not allowed)", i + 1, quoted(token)));
      }
      b_.push_back(-c);  // b = −c
    }
    const Index last = token_line_;
    const std::string_view token = next(false);
    if (token.empty()) {
      skip_line();
      return;
    }
    if (last == first_line) {
      fail(last,
           fmt::format(
               "c has more than m = {} entries ({} follows entry {})", m_, quoted(token), m_));
    }
    // c wrapped onto the next lines and ended inside one: the first line was short.
    fail(first_line,
         fmt::format(
             "c has {} entries on this line, fewer than m = {}; reading on, c would end inside "
             "line {}, before {} (c holds exactly m numbers and may wrap only at whole lines)",
             on_first_line,
             m_,
             last,
             quoted(token)));
  }

  /// An index in [lo, hi]; `rule` makes the explanation, only when it is needed.
  template <typename Rule>
  [[nodiscard]] Index parse_index(
      std::string_view token, std::string_view what, Index lo, Index hi, const Rule& rule) const {
    const long long v = require_integer(token, what);
    if (v < lo || v > hi) {
      fail(token_line_, fmt::format("{} {} out of range ({})", what, v, rule()));
    }
    return static_cast<Index>(v);
  }

  void read_entry(const std::array<std::string_view, 5>& field) {
    const Index mat = parse_index(field[0], "matrix index", 0, m_, [&] {
      return fmt::format("the file declares m = {}, so 0..{}; 0 is F0", m_, m_);
    });
    const Index blk = parse_index(field[1], "block index", 1, nblocks_, [&] {
      return fmt::format("the file declares {} block{}", nblocks_, nblocks_ == 1 ? "" : "s");
    });
    const BlockSpec& spec = blocks_[static_cast<std::size_t>(blk - 1)];
    const auto rule = [&] {
      return fmt::format(
          "block {} is {} of size {}",
          blk,
          spec.kind == BlockKind::kDiagonal ? "a diagonal block" : "a symmetric block",
          spec.size);
    };
    Index i = parse_index(field[2], "row index", 1, spec.size, rule);
    Index j = parse_index(field[3], "column index", 1, spec.size, rule);
    if (spec.kind == BlockKind::kDiagonal && i != j) {
      fail(token_line_,
           fmt::format("off-diagonal entry ({},{}) in diagonal block {} (entries of a diagonal "
                       "block need i = j)",
                       i,
                       j,
                       blk));
    }
    double value = 0;
    switch (to_double(field[4], value)) {
      case NumberError::kNone:
        break;
      case NumberError::kNotANumber:
        fail(token_line_, fmt::format("entry value {} is not a number", quoted(field[4])));
      case NumberError::kOutOfRange:
        fail(token_line_,
             fmt::format("entry value {} is outside the range of a double", quoted(field[4])));
      case NumberError::kNotFinite:
        fail(token_line_,
             fmt::format("entry value {} is not finite (NaN and Inf are not allowed)",
                         quoted(field[4])));
    }
    if (i > j) std::swap(i, j);  // as SDPA: (i, j) and (j, i) are one entry of a symmetric F
    entries_.push_back(RawEntry{mat, blk - 1, i - 1, j - 1, value, token_line_});
  }

  void read_entries() {
    // Bounded by the input, never by a declared count.
    entries_.reserve((text_.size() - pos_) / 40);
    while (!at_end()) {
      std::array<std::string_view, 5> field{};
      field[0] = next(false);
      if (field[0].empty()) {  // blank line
        skip_line();
        continue;
      }
      if (field[0][0] == '"' || field[0][0] == '*') {
        fail(token_line_, "comment line among the entries (comments may only precede m)");
      }
      for (std::size_t k = 1; k < field.size(); ++k) {
        field[k] = next(false);
        if (field[k].empty()) {
          fail(token_line_,
               fmt::format("entry has {} field{}, expected 5 (matno blkno i j value)",
                           k,
                           k == 1 ? "" : "s"));
        }
      }
      if (const std::string_view extra = next(false); !extra.empty()) {
        fail(token_line_,
             fmt::format(
                 "extra token {} after the entry (one entry per line: matno blkno i j value)",
                 quoted(extra)));
      }
      read_entry(field);
      skip_line();
    }
  }

  static bool same_place(const RawEntry& a, const RawEntry& b) {
    return a.matrix == b.matrix && a.block == b.block && a.col == b.col && a.row == b.row;
  }

  /// Sorts into canonical order (matrix, block, col, row) and rejects the duplicate that
  /// appears first in the file.
  void reject_duplicates() {
    std::sort(entries_.begin(), entries_.end(), [](const RawEntry& a, const RawEntry& b) {
      if (a.matrix != b.matrix) return a.matrix < b.matrix;
      if (a.block != b.block) return a.block < b.block;
      if (a.col != b.col) return a.col < b.col;
      if (a.row != b.row) return a.row < b.row;
      return a.line < b.line;
    });
    const RawEntry* first = nullptr;
    const RawEntry* again = nullptr;
    for (std::size_t k = 1; k < entries_.size(); ++k) {
      if (same_place(entries_[k - 1], entries_[k]) &&
          (again == nullptr || entries_[k].line < again->line)) {
        first = &entries_[k - 1];
        again = &entries_[k];
      }
    }
    if (again != nullptr) {
      // `first` may itself repeat an earlier line; name the earliest occurrence.
      while (first != entries_.data() && same_place(*(first - 1), *first)) --first;
      fail(again->line,
           fmt::format("duplicate entry: matrix {}, block {}, ({},{}) is also given on line {} "
                       "(each entry may appear once; (i,j) and (j,i) are the same entry)",
                       again->matrix,
                       again->block + 1,
                       again->row + 1,
                       again->col + 1,
                       first->line));
    }
  }

  /// Entries are sorted and unique: cut them into canonical BlockEntries, mapping
  /// A_i = −F_i and C = −F_0 and dropping exact zeros.
  Problem build() {
    Problem p;
    p.blocks = std::move(blocks_);
    p.b = Eigen::Map<const Eigen::VectorXd>(b_.data(), static_cast<Index>(b_.size()));
    p.A.resize(static_cast<std::size_t>(m_));
    for (std::size_t k = 0; k < entries_.size();) {
      const Index mat = entries_[k].matrix;
      const Index blk = entries_[k].block;
      BlockEntries part;
      part.block = blk;
      std::size_t end = k;  // this (matrix, block)'s entries are [k, end): one allocation each
      while (end < entries_.size() && entries_[end].matrix == mat && entries_[end].block == blk) {
        ++end;
      }
      part.row.reserve(end - k);
      part.col.reserve(end - k);
      part.value.reserve(end - k);
      for (; k < end; ++k) {
        const RawEntry& e = entries_[k];
        if (e.value == 0.0) continue;
        part.row.push_back(e.row);
        part.col.push_back(e.col);
        part.value.push_back(-e.value);
      }
      if (part.value.empty()) continue;
      SparseSymMatrix& S = mat == 0 ? p.C : p.A[static_cast<std::size_t>(mat - 1)];
      S.parts.push_back(std::move(part));
    }
    return p;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  Index line_ = 1;
  Index token_line_ = 1;
  bool seen_data_ = false;
  Index m_ = 0;
  Index nblocks_ = 0;
  std::vector<BlockSpec> blocks_;
  std::vector<double> b_;
  std::vector<RawEntry> entries_;
};

}  // namespace

Problem parse_sdpa(std::string_view text, const std::string& source) {
  return SdpaParser(text, source).parse();
}

}  // namespace delaylmi::sdp
