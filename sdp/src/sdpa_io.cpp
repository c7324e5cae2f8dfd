// SDPA sparse files: reading (plain or gzip-compressed; the format and its parser:
// sdpa_parser.cpp), writing, and results in SDPA-P/SDPA-D terms (sdp/sdpa_io.hpp).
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
#include <zlib.h>

#include <sdp/sdpa_io.hpp>
#include <sdp/status.hpp>


namespace delaylmi::sdp {
namespace {

/// Largest file (after decompression) read_sdpa() accepts.
constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

std::string read_plain(const std::filesystem::path& path, const std::string& name) {
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  errno = 0;
  const std::unique_ptr<std::FILE, Closer> file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    throw InvalidInput(fmt::format("{}: cannot open for reading ({})", name, errno_text(errno)));
  }
  std::string text;
  // Reserve the file's size (regular files) and read through a small uninitialised buffer: a
  // zero-filled 1 MB chunk cost 256 page faults, more than reading and parsing control1.
  std::error_code size_ec;
  const auto size = std::filesystem::file_size(path, size_ec);
  if (!size_ec && size <= kMaxInputBytes) text.reserve(static_cast<std::size_t>(size));
  std::array<char, std::size_t{1} << 16> chunk;  // filled by fread before use
  while (true) {
    const std::size_t n = std::fread(chunk.data(), 1, chunk.size(), file.get());
    if (text.size() + n > kMaxInputBytes) {
      throw InvalidInput(
          fmt::format("{}: larger than {} bytes (the reader's limit)", name, kMaxInputBytes));
    }
    text.append(chunk.data(), n);
    if (n < chunk.size()) break;
  }
  if (std::ferror(file.get()) != 0) {
    throw InvalidInput(fmt::format("{}: read error ({})", name, errno_text(errno)));
  }
  return text;
}

std::string read_gzip(const std::filesystem::path& path, const std::string& name) {
  struct Closer {
    void operator()(gzFile f) const { gzclose(f); }
  };
  errno = 0;
  std::unique_ptr<gzFile_s, Closer> file(gzopen(path.c_str(), "rb"));
  if (!file) {
    throw InvalidInput(fmt::format("{}: cannot open for reading ({})",
                                   name,
                                   errno != 0 ? errno_text(errno) : "out of memory"));
  }
  gzbuffer(file.get(), 1U << 17);
  std::string text;
  constexpr unsigned kChunk = 1U << 20;
  const std::unique_ptr<char[]> chunk(new char[kChunk]);  // uninitialised: gzread fills it
  while (true) {
    const int n = gzread(file.get(), chunk.get(), kChunk);
    if (n < 0) {
      int err = Z_OK;
      const char* msg = gzerror(file.get(), &err);
      throw InvalidInput(fmt::format("{}: corrupt gzip data ({})",
                                     name,
                                     err == Z_ERRNO ? errno_text(errno) : std::string(msg)));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > kMaxInputBytes) {
      throw InvalidInput(fmt::format(
          "{}: decompresses to more than {} bytes (the reader's limit)", name, kMaxInputBytes));
    }
    text.append(chunk.get(), static_cast<std::size_t>(n));
  }
  int err = Z_OK;
  gzerror(file.get(), &err);
  // Z_BUF_ERROR: the input ended inside a gzip stream.
  const int closed = gzclose(file.release());
  if (err == Z_BUF_ERROR || closed == Z_BUF_ERROR) {
    throw InvalidInput(
        fmt::format("{}: truncated gzip file (the compressed stream ends early)", name));
  }
  if (closed != Z_OK) {
    throw InvalidInput(fmt::format("{}: gzip error {} while closing", name, closed));
  }
  return text;
}

/// Appends v with 17 significant digits (enough to round-trip every double).
void append_double(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto r =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 17);
  out.append(buf.data(), static_cast<std::size_t>(r.ptr - buf.data()));
}

void append_integer(std::string& out, Index v) {
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), static_cast<std::size_t>(r.ptr - buf.data()));
}

}  // namespace

Problem read_sdpa(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InvalidInput(fmt::format("{}: cannot open for reading (it is a directory)", name));
  }
  std::string text = path.extension() == ".gz" ? read_gzip(path, name) : read_plain(path, name);
  // A compressed file without the .gz suffix: decompress it rather than report its bytes.
  if (text.size() >= 2 && text[0] == '\x1f' && text[1] == '\x8b') text = read_gzip(path, name);
  return parse_sdpa(text, name);
}

void write_sdpa(const Problem& problem, std::ostream& out) {
  problem.validate();
  // Built in pieces of about 1 MB so a large problem is not held twice in memory.
  constexpr std::size_t kFlushBytes = std::size_t{1} << 20;
  std::string s;
  s.reserve(kFlushBytes + 4096);
  const auto flush = [&](bool force) {
    if (force || s.size() >= kFlushBytes) {
      out.write(s.data(), static_cast<std::streamsize>(s.size()));
      s.clear();
    }
  };
  s += "\"SDPA sparse format, written by delaylmi (F_i = -A_i, F_0 = -C, c = -b)\n";
  append_integer(s, problem.num_constraints());
  s += '\n';
  append_integer(s, static_cast<Index>(problem.blocks.size()));
  s += '\n';
  for (std::size_t k = 0; k < problem.blocks.size(); ++k) {
    if (k > 0) s += ' ';
    const BlockSpec& spec = problem.blocks[k];
    append_integer(s, spec.kind == BlockKind::kDiagonal ? -spec.size : spec.size);
    flush(false);
  }
  s += '\n';
  for (Index i = 0; i < problem.num_constraints(); ++i) {
    if (i > 0) s += ' ';
    append_double(s, -problem.b[i]);  // c = −b
    flush(false);
  }
  s += '\n';
  const auto write_matrix = [&](Index matno, const SparseSymMatrix& S) {
    for (const BlockEntries& part : S.parts) {
      for (std::size_t k = 0; k < part.value.size(); ++k) {
        append_integer(s, matno);
        s += ' ';
        append_integer(s, part.block + 1);
        s += ' ';
        append_integer(s, part.row[k] + 1);
        s += ' ';
        append_integer(s, part.col[k] + 1);
        s += ' ';
        append_double(s, -part.value[k]);  // F_i = −A_i, F_0 = −C
        s += '\n';
        flush(false);
      }
    }
  };
  write_matrix(0, problem.C);
  for (std::size_t i = 0; i < problem.A.size(); ++i) {
    write_matrix(static_cast<Index>(i + 1), problem.A[i]);
  }
  flush(true);
  if (!out) throw std::runtime_error("write_sdpa: the output stream failed");
}

void write_sdpa(const Problem& problem, const std::filesystem::path& path) {
  problem.validate();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw InvalidInput(
        fmt::format("{}: cannot open for writing ({})", path.string(), errno_text(errno)));
  }
  write_sdpa(problem, out);
  out.close();
  if (!out) throw std::runtime_error(fmt::format("{}: write failed", path.string()));
}

SdpaReport to_sdpa_convention(const Result& result) {
  SdpaReport r;
  // SDPA-P is the internal (D) and SDPA-D the internal (P): names and signs swap.
  switch (result.status) {
    case Status::kPrimalInfeasible:
      r.status = "dual_infeasible";
      break;
    case Status::kDualInfeasible:
      r.status = "primal_infeasible";
      break;
    default:
      r.status = std::string(to_string(result.status));
      break;
  }
  r.primal_objective = -result.info.dual_objective;  // cᵀx = −bᵀy
  r.dual_objective = -result.info.primal_objective;  // <F_0, Y> = −<C, X>
  r.relative_gap = result.info.gap_rel;
  r.relative_complementarity = result.info.complementarity_rel;
  r.primal_infeasibility = result.info.dual_infeasibility;
  r.dual_infeasibility = result.info.primal_infeasibility;
  r.message = swap_primal_dual_names(result.info.message);
  return r;
}

RigorousBounds to_sdpa_convention(const RigorousBounds& bounds) {
  RigorousBounds out = bounds;
  out.lower = -bounds.upper;
  out.upper = -bounds.lower;
  out.lower_status = bounds.upper_status;
  out.upper_status = bounds.lower_status;
  out.lower_reason = bounds.upper_reason;
  out.upper_reason = bounds.lower_reason;
  return out;
}

}  // namespace delaylmi::sdp
