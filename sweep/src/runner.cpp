// Running a sweep on worker threads (sweep/runner.hpp), and the results as they arrive
// (results_writer.hpp).
#include <sweep/runner.hpp>

#include <algorithm>
#include <atomic>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "results_writer.hpp"

namespace delaylmi::sweep {

ResultsWriter::ResultsWriter(const SweepSpec& spec, const RunOptions& options)
    : spec_(spec), options_(options), t0_(std::chrono::steady_clock::now()) {
  progress_.total = spec.num_points();
  if (options.out.empty()) return;
  const std::filesystem::path& path = options.out;
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0) {
    for (PointResult& r : read_results(spec, path)) known_[r.index] = std::move(r);
    // A row cut off by a crash (no line break after it) was not read; cut it from the file
    // too, so that the rows appended now start on a line of their own.
    std::string text;
    {
      std::ifstream in(path, std::ios::binary);
      text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t last_break = text.rfind('\n');
    const bool header_only = last_break == std::string::npos;  // without its line break
    if (!text.empty() && text.back() != '\n' && !header_only) {
      std::filesystem::resize_file(path, last_break + 1, ec);
      if (ec) {
        throw std::invalid_argument(fmt::format("{}: cannot remove its incomplete last line ({})",
                                                path.string(), ec.message()));
      }
    }
    out_.open(path, std::ios::app);
    if (out_ && header_only) out_ << '\n';
  } else {
    out_.open(path, std::ios::app);
    if (out_) out_ << csv_header_line(spec) << '\n';
  }
  out_.flush();
  if (!out_) throw std::invalid_argument(fmt::format("{}: cannot open for writing", path.string()));
  skipped_ = known_.size();
}

std::vector<std::size_t> ResultsWriter::pending(std::size_t limit) {
  std::vector<std::size_t> p;
  for (std::size_t i = 0; i < spec_.num_points() && (limit == 0 || p.size() < limit); ++i) {
    if (known_.count(i) == 0) p.push_back(i);
  }
  progress_.pending = p.size();
  return p;
}

void ResultsWriter::add(PointResult r) {
  if (out_.is_open()) {
    out_ << csv_row(r) << '\n';
    out_.flush();
    if (!out_ && write_error_.empty()) {
      write_error_ = fmt::format("{}: write failed", options_.out.string());
    }
  }
  known_[r.index] = std::move(r);
  ++progress_.done;
  progress_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  if (options_.progress) options_.progress(progress_);
}

RunSummary ResultsWriter::finish() {
  if (!write_error_.empty()) throw std::runtime_error(write_error_);
  RunSummary s;
  s.skipped = skipped_;
  s.computed = progress_.done;
  for (auto& [index, r] : known_) s.points.push_back(std::move(r));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  return s;
}

RunSummary run_sweep(const SweepSpec& spec, const RunOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("--jobs: expected at least 1 worker");
  ResultsWriter writer(spec, options);
  const std::vector<std::size_t> pending = writer.pending(options.max_points);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  const auto worker = [&] {
    while (true) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      PointResult r = evaluate_point(spec, pending[k]);
      const std::lock_guard<std::mutex> lock(mutex);
      writer.add(std::move(r));
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(options.jobs), std::max<std::size_t>(1, pending.size()));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  return writer.finish();
}

}  // namespace delaylmi::sweep
