// External SDP programs as cross-check backends. Both read the SDPA file that sdp::write_sdpa
// writes; their "x" (SDPA-P variables) is the internal y (sdp/sdpa_io.hpp).
#include "external_solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sdp/sdpa_io.hpp>

namespace delaylmi::lmi {

namespace fs = std::filesystem;

namespace {

std::atomic<int> run_counter{0};

// A scratch directory removed on scope exit.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() / fmt::format("delaylmi-lmi-{}-{}",
                                                      static_cast<long>(::getpid()),
                                                      run_counter.fetch_add(1))) {
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir(ScratchDir&&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

int run(const std::string& command) {
  const int rc = std::system(command.c_str());  // NOLINT(cert-env33-c): paths are ours
  if (rc == -1) return -1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// p in single quotes for the shell (a quote inside becomes '\''). Built by appending: GCC 12
/// warns (-Wrestrict, a false positive) on "'" + std::string at -O3.
std::string quote(const fs::path& p) {
  std::string out(1, '\'');
  for (const char ch : p.string()) {
    if (ch == '\'') {
      out += "'\\''";
    } else {
      out += ch;
    }
  }
  out += '\'';
  return out;
}

std::optional<Eigen::VectorXd> read_vector_line(const std::string& line, Index m) {
  std::istringstream in(line);
  std::vector<double> v;
  double x = 0;
  while (in >> x) v.push_back(x);
  if (static_cast<Index>(v.size()) != m) return std::nullopt;
  Eigen::VectorXd y(m);
  for (Index i = 0; i < m; ++i) y[i] = v[static_cast<std::size_t>(i)];
  if (!y.allFinite()) return std::nullopt;
  return y;
}

// CSDP solution file: line 1 = y; then "1 b i j v" (Z) and "2 b i j v" (X) entries.
bool read_csdp_solution(const fs::path& file,
                        const sdp::Problem& p,
                        Eigen::VectorXd& y,
                        sdp::BlockMatrix& X) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  auto yy = read_vector_line(line, p.num_constraints());
  if (!yy) return false;
  y = *yy;
  X = sdp::zeros(p.blocks);
  int mat = 0;
  long b = 0;
  long i = 0;
  long j = 0;
  double v = 0;
  while (in >> mat >> b >> i >> j >> v) {
    if (mat != 2) continue;
    if (b < 1 || b > static_cast<long>(p.blocks.size())) return false;
    const auto k = static_cast<std::size_t>(b - 1);
    const Index n = p.blocks[k].size;
    if (i < 1 || j < 1 || i > n || j > n) return false;
    if (p.blocks[k].kind == sdp::BlockKind::kDiagonal) {
      X.blocks[k](i - 1, 0) = v;
    } else {
      X.blocks[k](i - 1, j - 1) = v;
      X.blocks[k](j - 1, i - 1) = v;
    }
  }
  return true;
}

// Internal (D) infeasible: X ⪰ 0, A(X) ≈ 0, <C,X> < 0 (checked from the data).
bool certifies_infeasibility(const sdp::Problem& p, const sdp::BlockMatrix& X, std::string& why) {
  const double cx = sdp::inner(p.C, X, p.blocks);
  if (!(cx < 0)) {
    why = fmt::format("<C,X> = {:.3g} is not negative", cx);
    return false;
  }
  const double scale = -cx;
  const double ax = sdp::apply_A(p, X).norm() / scale;
  const double lmin = sdp::min_eigenvalue(X, p.blocks) / scale;
  why = fmt::format("‖A(X)‖/|<C,X>| = {:.3g}, λmin(X)/|<C,X>| = {:.3g}", ax, lmin);
  return ax <= 1e-6 && lmin >= -1e-8;
}

// Internal (P) infeasible (LMI unbounded): bᵀy > 0 and A*(y) ⪯ 0.
bool certifies_unboundedness(const sdp::Problem& p, const Eigen::VectorXd& y, std::string& why) {
  const double by = p.b.dot(y);
  if (!(by > 0)) {
    why = fmt::format("bᵀy = {:.3g} is not positive", by);
    return false;
  }
  const sdp::BlockMatrix Aty = sdp::apply_At(p, y);
  double lmax = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.blocks.size(); ++k) {
    const auto& B = Aty.blocks[k];
    if (p.blocks[k].kind == sdp::BlockKind::kDiagonal) {
      lmax = std::max(lmax, B.maxCoeff());
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
      lmax = std::max(lmax, es.eigenvalues().maxCoeff());
    }
  }
  why = fmt::format("λmax(A*(y))/bᵀy = {:.3g}", lmax / by);
  return lmax / by <= 1e-8;
}

ExternalOutcome run_csdp(const sdp::Problem& p, const std::string& program) {
  ExternalOutcome out;
  ScratchDir dir;
  const fs::path in = dir.path() / "problem.dat-s";
  const fs::path sol = dir.path() / "problem.sol";
  const fs::path log = dir.path() / "csdp.log";
  sdp::write_sdpa(p, in);
  out.exit_code =
      run(fmt::format("{} {} {} > {} 2>&1", program, quote(in), quote(sol), quote(log)));
  Eigen::VectorXd y;
  sdp::BlockMatrix X;
  const bool have = read_csdp_solution(sol, p, y, X);
  std::string why;
  switch (out.exit_code) {
    case 0:
      out.kind = have ? ExternalOutcome::Kind::kPoint : ExternalOutcome::Kind::kFailure;
      out.message = have ? "csdp: success" : "csdp: success, but its solution file is unreadable";
      break;
    case 1:  // CSDP's primal (SDPA-D) infeasible: the LMI problem is unbounded.
      if (have && certifies_unboundedness(p, y, why)) {
        out.kind = ExternalOutcome::Kind::kUnbounded;
        out.message = "csdp: unbounded, ray re-checked (" + why + ")";
      } else {
        out.kind = ExternalOutcome::Kind::kFailure;
        out.message = "csdp reports primal infeasibility; its ray fails the check (" + why + ")";
      }
      return out;
    case 2:  // CSDP's dual (SDPA-P, the LMIs) infeasible.
      if (have && certifies_infeasibility(p, X, why)) {
        out.kind = ExternalOutcome::Kind::kInfeasible;
        out.message = "csdp: infeasible, certificate re-checked (" + why + ")";
      } else {
        out.kind = ExternalOutcome::Kind::kFailure;
        out.message =
            "csdp reports dual infeasibility; its certificate fails the check (" + why + ")";
      }
      return out;
    default:
      out.kind = ExternalOutcome::Kind::kFailure;
      out.message = fmt::format("csdp exit code {} ({})",
                                out.exit_code,
                                out.exit_code == 3 ? "partial success" : "failure");
      break;
  }
  if (have) out.y = y;
  return out;
}

ExternalOutcome run_sdpa(const sdp::Problem& p, const std::string& program) {
  ExternalOutcome out;
  ScratchDir dir;
  const fs::path in = dir.path() / "problem.dat-s";
  const fs::path res = dir.path() / "problem.out";
  const fs::path param = dir.path() / "param.sdpa";
  const fs::path log = dir.path() / "sdpa.log";
  sdp::write_sdpa(p, in);
  {
    std::ofstream prm(param);
    prm << "100\tunsigned int maxIteration;\n1.0E-7\tdouble 0.0 < epsilonStar;\n"
           "1.0E2\tdouble 0.0 < lambdaStar;\n2.0\tdouble 1.0 < omegaStar;\n"
           "-1.0E5\tdouble lowerBound;\n1.0E5\tdouble upperBound;\n"
           "0.1\tdouble 0.0 <= betaStar < 1.0;\n0.2\tdouble 0.0 <= betaBar < 1.0;\n"
           "0.9\tdouble 0.0 < gammaStar < 1.0;\n1.0E-7\tdouble 0.0 < epsilonDash;\n"
           "%+.17e\tchar* xPrint;\nNOPRINT\tchar* XPrint;\nNOPRINT\tchar* YPrint;\n"
           "%+10.16e\tchar* infPrint;\n";
  }
  out.exit_code = run(fmt::format("cd {} && {} -ds {} -o {} -p {} > {} 2>&1",
                                  quote(dir.path()),
                                  program,
                                  quote(in),
                                  quote(res),
                                  quote(param),
                                  quote(log)));
  std::ifstream f(res);
  std::string line;
  std::string phase;
  std::optional<Eigen::VectorXd> y;
  while (std::getline(f, line)) {
    if (line.rfind("phase.value", 0) == 0) {
      const auto eq = line.find('=');
      std::istringstream s(line.substr(eq + 1));
      s >> phase;
    } else if (line.rfind("xVec", 0) == 0) {
      std::string next;
      line.clear();
      while (line.find('}') == std::string::npos && std::getline(f, next)) line += " " + next;
      std::replace_if(
          line.begin(), line.end(), [](char c) { return c == '{' || c == '}' || c == ','; }, ' ');
      y = read_vector_line(line, p.num_constraints());
    }
  }
  out.y = y;
  if (phase == "pdOPT" && y) {
    out.kind = ExternalOutcome::Kind::kPoint;
    out.message = "sdpa: pdOPT";
  } else {
    out.kind = ExternalOutcome::Kind::kFailure;
    out.message = phase.empty()
                      ? fmt::format("sdpa exit code {}, no result file", out.exit_code)
                      : fmt::format("sdpa: {} (delaylmi re-checks only the point)", phase);
  }
  return out;
}

}  // namespace

bool program_available(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");  // NOLINT(concurrency-mt-unsafe)
  if (path == nullptr) return false;
  std::istringstream dirs(path);
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (!d.empty() && ::access((fs::path(d) / program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

ExternalOutcome solve_external(const sdp::Problem& sdp,
                               Backend backend,
                               const std::string& program) {
  const std::string prog = !program.empty() ? program : to_string(backend);
  if (!program_available(prog)) {
    ExternalOutcome out;
    out.kind = ExternalOutcome::Kind::kUnavailable;
    out.message = fmt::format("'{}' is not installed (not found on PATH)", prog);
    return out;
  }
  try {
    return backend == Backend::kCsdp ? run_csdp(sdp, prog) : run_sdpa(sdp, prog);
  } catch (const std::exception& e) {
    ExternalOutcome out;
    out.kind = ExternalOutcome::Kind::kFailure;
    out.message = fmt::format("running {}: {}", prog, e.what());
    return out;
  }
}

}  // namespace delaylmi::lmi
