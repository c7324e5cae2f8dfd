// Running a sweep on worker threads (sweep/runner.hpp).
#include <sweep/runner.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace delaylmi::sweep {

RunSummary run_sweep(const SweepSpec& spec, const RunOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("--jobs: expected at least 1 worker");
  const auto t0 = std::chrono::steady_clock::now();
  RunSummary summary;
  std::map<std::size_t, PointResult> known;
  std::ofstream out;
  if (!options.out.empty()) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(options.out, ec);
    if (exists && std::filesystem::file_size(options.out, ec) > 0) {
      for (PointResult& r : read_results(spec, options.out)) known[r.index] = std::move(r);
      // A row cut off by a crash (no line break after it) was dropped by read_results; cut it
      // from the file too, so that the rows appended now start on a line of their own.
      std::string text;
      {
        std::ifstream in(options.out, std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      }
      const std::size_t last_break = text.rfind('\n');
      const bool header_only = last_break == std::string::npos;  // and no line break after it
      if (!text.empty() && text.back() != '\n' && !header_only) {
        std::filesystem::resize_file(options.out, last_break + 1, ec);
        if (ec) {
          throw std::invalid_argument(fmt::format("{}: cannot remove its incomplete last line ({})",
                                                  options.out.string(), ec.message()));
        }
      }
      out.open(options.out, std::ios::app);
      if (out && header_only) out << '\n';
    } else {
      out.open(options.out, std::ios::app);
      if (out) out << csv_header_line(spec) << '\n';
    }
    if (!out) {
      throw std::invalid_argument(
          fmt::format("{}: cannot open for writing", options.out.string()));
    }
    out.flush();
  }
  summary.skipped = known.size();
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < spec.num_points(); ++i) {
    if (known.count(i) == 0) pending.push_back(i);
  }
  if (options.max_points > 0 && pending.size() > options.max_points) {
    pending.resize(options.max_points);
  }
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  Progress progress;
  progress.pending = pending.size();
  progress.total = spec.num_points();
  std::string write_error;
  const auto worker = [&] {
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      PointResult r = evaluate_point(spec, pending[k]);
      const std::lock_guard<std::mutex> lock(mutex);
      if (out.is_open()) {
        out << csv_row(r) << '\n';
        out.flush();
        if (!out && write_error.empty()) {
          write_error = fmt::format("{}: write failed", options.out.string());
        }
      }
      known[r.index] = std::move(r);
      ++progress.done;
      progress.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (options.progress) options.progress(progress);
    }
  };
  const int threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(options.jobs), std::max<std::size_t>(1, pending.size())));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (!write_error.empty()) throw std::runtime_error(write_error);
  summary.computed = progress.done;
  for (auto& [index, r] : known) summary.points.push_back(std::move(r));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace delaylmi::sweep
