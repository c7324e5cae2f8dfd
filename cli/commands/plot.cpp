#include "commands/plot.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <system_error>

#include <fmt/core.h>
#include <sys/wait.h>

namespace delaylmi::cli {
namespace {

namespace fs = std::filesystem;

// A shell word: '…' with embedded quotes as '\''.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Exit status of a shell command (-1 if it did not exit normally).
int shell(const std::string& command) {
  const int status = std::system(command.c_str());  // NOLINT(cert-env33-c): runs gnuplot
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool gnuplot_has_terminal(const char* terminal) {
  return shell(fmt::format("gnuplot -e 'set terminal {}' > /dev/null 2>&1 < /dev/null",
                           terminal)) == 0;
}

// A private directory under the system's temporary directory, removed by the destructor.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::string pattern = (fs::temp_directory_path() / "delaylmi-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error(fmt::format(
          "cannot create a temporary directory for the plot data ({})", std::strerror(errno)));
    }
    path_ = pattern;
  }
  ~TemporaryDirectory() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  TemporaryDirectory(TemporaryDirectory&&) = delete;
  TemporaryDirectory& operator=(TemporaryDirectory&&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_file(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  write(out);
  out.close();
  if (!out) throw std::runtime_error(fmt::format("error writing {}", path.string()));
}

std::string first_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    out = line;
    break;
  }
  return out;
}

}  // namespace

std::string gnuplot_path(const fs::path& p) {
  std::string out = "'";
  for (const char c : p.string()) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

PlotTerminal plot_terminal(const fs::path& output) {
  PlotTerminal t{"svg", output, ""};
  if (output.extension() != ".png") return t;
  if (gnuplot_has_terminal("pngcairo")) {
    t.terminal = "pngcairo";
  } else if (gnuplot_has_terminal("png")) {
    t.terminal = "png";
  } else {
    t.output.replace_extension(".svg");
    t.note = fmt::format("no PNG terminal in gnuplot: wrote {} instead", t.output.string());
  }
  return t;
}

PlotResult run_gnuplot(const std::vector<PlotData>& data,
                       const std::function<std::string(const fs::path& dir)>& script,
                       const std::string& keep_dir) {
  std::optional<TemporaryDirectory> temporary;
  fs::path dir;
  if (keep_dir.empty()) {
    temporary.emplace();
    dir = temporary->path();
  } else {
    dir = keep_dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      throw std::runtime_error(
          fmt::format("--plot-data {}: cannot create the directory ({})", keep_dir, ec.message()));
    }
  }
  for (const auto& d : data) write_file(dir / d.name, d.write);
  const fs::path gp = dir / "plot.gp";
  const std::string text = script(dir);
  write_file(gp, [&](std::ostream& out) { out << text; });
  const fs::path log = dir / "gnuplot.log";
  const int rc = shell(fmt::format("gnuplot {} > /dev/null 2> {} < /dev/null",
                                   shell_quote(gp.string()),
                                   shell_quote(log.string())));
  PlotResult r;
  if (rc == 0) {
    r.outcome = PlotOutcome::kWritten;
  } else if (rc == 127) {
    r.outcome = PlotOutcome::kNoGnuplot;
    r.message = "gnuplot is not installed";
  } else {
    r.outcome = PlotOutcome::kGnuplotFailed;
    const std::string why = first_line(log);
    r.message = why.empty() ? fmt::format("gnuplot failed (exit code {})", rc)
                            : fmt::format("gnuplot failed: {}", why);
  }
  if (!keep_dir.empty()) {
    std::error_code ec;
    fs::remove(log, ec);
    r.data_dir = dir;
  }
  return r;
}

CLI::Option* add_plot_data_option(CLI::App* cmd, std::string& dir) {
  return cmd
      ->add_option("--plot-data",
                   dir,
                   "Keep the plot's data files and gnuplot script (plot.gp) in this directory "
                   "(by default they are temporary)")
      ->check(CLI::Validator(
          [](std::string& p) -> std::string {
            std::error_code ec;
            if (fs::exists(p, ec) && !fs::is_directory(p, ec))
              return "exists and is not a directory";
            return {};
          },
          "DIR",
          "directory"));
}

}  // namespace delaylmi::cli
