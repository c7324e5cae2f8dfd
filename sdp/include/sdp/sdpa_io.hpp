#pragma once
/// \file
/// SDPA sparse format (`.dat-s`, optionally gzip-compressed `.dat-s.gz`) reader and writer.
///
/// The file describes, in SDPA's own convention,
///   (SDPA-P)  minimise cᵀx   subject to  F(x) = Σ_i x_i F_i − F_0 ⪰ 0
///   (SDPA-D)  maximise <F_0, Y>  subject to  <F_i, Y> = c_i,  Y ⪰ 0.
/// It maps onto the internal form of problem.hpp by  y = x,  A_i = −F_i,  C = −F_0,  b = −c:
///   internal (D) max bᵀy s.t. C − Σ y_i A_i = F(x) ⪰ 0   is SDPA-P with  cᵀx = −bᵀy,
///   internal (P) min <C,X> s.t. <A_i,X> = b_i           is SDPA-D with  <F_0,Y> = −<C,X>.
/// So SDPA's "primal" is the internal dual: SdpaReport swaps names and signs accordingly.
/// SDPLIB's optimal values are in SDPA's convention.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>

#include <sdp/problem.hpp>
#include <sdp/result.hpp>
#include <sdp/rigorous_bounds.hpp>

namespace delaylmi::sdp {

/// Parses SDPA sparse text. `source` names the input in error messages ("file.dat-s:12: ...").
/// Accepts comments (lines starting with '"' or '*' before the data), the punctuation
/// `{ } ( ) ,` as whitespace, negative block sizes for diagonal (LP) blocks, and entries with
/// i > j (stored as (j, i), as SDPA does). Rejects, with line number and reason: a missing or
/// non-integer count, a block size of 0, indices out of range, an off-diagonal entry in a
/// diagonal block, duplicate entries, NaN/Inf, trailing garbage. Throws InvalidInput.
[[nodiscard]] Problem parse_sdpa(std::string_view text, const std::string& source = "<input>");
/// Reads a file (gzip-compressed when it ends in `.gz`). Throws InvalidInput.
[[nodiscard]] Problem read_sdpa(const std::filesystem::path& path);
/// Writes the problem in SDPA sparse format (full precision, 17 significant digits).
void write_sdpa(const Problem& problem, std::ostream& out);
void write_sdpa(const Problem& problem, const std::filesystem::path& path);

/// A result restated in SDPA's convention (see the file comment).
struct SdpaReport {
  std::string status;              // "optimal", "primal_infeasible" (SDPA-P infeasible), ...
  double primal_objective = 0;     // SDPA-P: cᵀx = −bᵀy
  double dual_objective = 0;       // SDPA-D: <F_0, Y> = −<C, X>
  double relative_gap = 0;
  double relative_complementarity = 0;  // <X, Z> / (1 + |pobj| + |dobj|) (the same in both)
  double primal_infeasibility = 0; // of SDPA-P = internal dual infeasibility
  double dual_infeasibility = 0;   // of SDPA-D = internal primal infeasibility
  std::string message;             // Info::message with primal and dual named as SDPA does
};
[[nodiscard]] SdpaReport to_sdpa_convention(const Result& result);

/// Rigorous bounds restated for the file: they bound the SDPA-D optimal value
/// max <F_0,Y> = −p*, so lower = −(internal upper) and upper = −(internal lower), each with
/// its status and reason (which name the LMI and equality forms, the same in both conventions).
[[nodiscard]] RigorousBounds to_sdpa_convention(const RigorousBounds& bounds);

/// A message of the solver restated in SDPA's naming: the words primal and dual (any case,
/// as whole words or word prefixes such as "primal_infeasible") and the labels (P) and (D)
/// swapped. Formulas (bᵀy, <C,X>, A*(y)) keep the internal notation of problem.hpp.
[[nodiscard]] std::string swap_primal_dual_names(std::string_view message);

}  // namespace delaylmi::sdp
