// Parameter sweeps (sweep/): the [sweep] table and its errors, the grid, the problem file at a
// point, results independent of the number of workers, one bad point not stopping the sweep,
// and resuming from the results file (also after a row cut off by a crash).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <problems/delay_system/delay_system_problem.hpp>
#include <problems/teleoperation/teleoperation_problem.hpp>
#include <sweep/runner.hpp>
#include <sweep/sweep.hpp>

namespace delaylmi {
namespace {

namespace tp = problems::teleoperation;

std::string paper_with(const std::string& sweep_table) {
  return std::string(tp::embedded_paper_toml()) + "\n" + sweep_table;
}

// Two K_m values (one invalid: a negative gain) × two alpha_m values, δmax at 1 s.
const char* kDoaGrid = R"([sweep]
command = "teleop doa"
delay = 1.0
[[sweep.axis]]
key = "controller.K_m"
values = [-0.3, 0.3, 0.5]
[[sweep.axis]]
key = "controller.alpha_m"
values = { linspace = [2.0, 3.0, 2] }
)";

std::string message_of(const std::string& text) {
  try {
    (void)sweep::parse_sweep(text, "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, ReadsTheGridWithTheLastAxisFastest) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(kDoaGrid), "t.toml");
  EXPECT_EQ(s.command, sweep::Command::kTeleopDoa);
  EXPECT_DOUBLE_EQ(s.delay, 1.0);
  ASSERT_EQ(s.axes.size(), 2U);
  EXPECT_EQ(s.num_points(), 6U);
  EXPECT_EQ(s.coordinates(0), (std::vector<double>{-0.3, 2.0}));
  EXPECT_EQ(s.coordinates(1), (std::vector<double>{-0.3, 3.0}));
  EXPECT_EQ(s.coordinates(5), (std::vector<double>{0.5, 3.0}));
  // The base file has no [sweep] table, and every other number as written.
  EXPECT_EQ(s.base_text.find("sweep"), std::string::npos);
  const tp::TeleoperationProblem a = tp::parse_teleoperation(s.base_text, "base");
  const tp::TeleoperationProblem b = tp::paper_teleoperation();
  EXPECT_EQ(a.K_m, b.K_m);
  EXPECT_EQ(a.alpha_s, b.alpha_s);
  EXPECT_EQ(a.master.masses, b.master.masses);
  EXPECT_EQ(a.slave.lengths, b.slave.lengths);
  EXPECT_EQ(a.mu1, b.mu1);
  EXPECT_EQ(a.mu2, b.mu2);
  EXPECT_EQ(a.simulation.step_seconds, b.simulation.step_seconds);
  // At a point, exactly the axis keys change.
  const tp::TeleoperationProblem p =
      tp::parse_teleoperation(sweep::point_problem_text(s, {0.5, 2.0}), "point");
  EXPECT_EQ(p.K_m(0, 0), 0.5);
  EXPECT_EQ(p.alpha_m(1, 1), 2.0);
  EXPECT_EQ(p.K_s, b.K_s);
}

TEST(SweepSpec, LinspaceAndLogspaceHaveExactEndpoints) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(R"([sweep]
command = "teleop max-delay"
[[sweep.axis]]
key = "controller.K_m"
values = { logspace = [0.1, 1.0, 5] }
[[sweep.axis]]
key = "controller.K_s"
values = { linspace = [0.1, 0.7, 7] }
)"),
                                               "t.toml");
  ASSERT_EQ(s.axes[0].values.size(), 5U);
  EXPECT_EQ(s.axes[0].values.front(), 0.1);
  EXPECT_EQ(s.axes[0].values.back(), 1.0);
  EXPECT_NEAR(s.axes[0].values[2], std::sqrt(0.1), 1e-15);
  EXPECT_EQ(s.axes[1].values.back(), 0.7);
  EXPECT_NEAR(s.axes[1].values[3], 0.4, 1e-15);
}

TEST(SweepSpec, RejectsBadTablesNamingThePlace) {
  EXPECT_NE(message_of(std::string(tp::embedded_paper_toml())).find("no [sweep] table"),
            std::string::npos);
  EXPECT_NE(message_of(paper_with("[sweep]\ncommand = \"teleop doa\"\nbogus = 1\n"))
                .find("unknown key 'sweep.bogus'"),
            std::string::npos);
  EXPECT_NE(message_of(paper_with("[sweep]\ncommand = \"receptance\"\n[[sweep.axis]]\nkey = "
                                  "\"controller.K_m\"\nvalues = [1.0]\n"))
                .find("sweep.command"),
            std::string::npos);
  EXPECT_NE(message_of(paper_with("[sweep]\ncommand = \"teleop doa\"\n")).find("[[sweep.axis]]"),
            std::string::npos);
  const auto axis = [](const std::string& key, const std::string& values) {
    return paper_with("[sweep]\ncommand = \"teleop doa\"\n[[sweep.axis]]\nkey = \"" + key +
                      "\"\nvalues = " + values + "\n");
  };
  EXPECT_NE(message_of(axis("controller.K_x", "[1.0]")).find("names no number"), std::string::npos);
  EXPECT_NE(message_of(axis("source.title", "[1.0]")).find("names no number"), std::string::npos);
  EXPECT_NE(message_of(axis("controller.K_m", "[]")).find("empty"), std::string::npos);
  EXPECT_NE(message_of(axis("controller.K_m", "[1.0, nan]")).find("finite"), std::string::npos);
  EXPECT_NE(message_of(axis("controller.K_m", "{ linspace = [0.1, 1.0, 0] }")).find("count"),
            std::string::npos);
  EXPECT_NE(message_of(axis("controller.K_m", "{ logspace = [-1.0, 1.0, 3] }")).find("> 0"),
            std::string::npos);
  EXPECT_NE(message_of(axis("controller.K_m", "{ linspace = [1.0, 2.0, 1000001] }")).find("count"),
            std::string::npos);
  // The message names the file and the line of the offending value.
  EXPECT_NE(message_of(axis("controller.K_m", "[]")).find("t.toml:"), std::string::npos);
}

TEST(SweepSpec, AnAxisOfSeveralKeysSetsThemAllAndMarksArePoints) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(R"([sweep]
command = "teleop max-delay"
mark = [[0.3, 3.0], [0.2, 2.5]]
[[sweep.axis]]
keys = ["controller.K_m", "controller.K_s"]
values = [0.2, 0.4]
[[sweep.axis]]
key = "controller.alpha_m"
values = [2.5, 3.0]
)"),
                                               "t.toml");
  ASSERT_EQ(s.axes.size(), 2U);
  EXPECT_EQ(s.axes[0].key, "controller.K_m = controller.K_s");
  EXPECT_EQ(s.axes[0].keys, (std::vector<std::string>{"controller.K_m", "controller.K_s"}));
  EXPECT_EQ(s.axes[1].keys, (std::vector<std::string>{"controller.alpha_m"}));
  EXPECT_EQ(s.marks, (std::vector<std::vector<double>>{{0.3, 3.0}, {0.2, 2.5}}));
  const tp::TeleoperationProblem p =
      tp::parse_teleoperation(sweep::point_problem_text(s, s.coordinates(3)), "point");
  EXPECT_EQ(p.K_m(0, 0), 0.4);
  EXPECT_EQ(p.K_s(1, 1), 0.4);
  EXPECT_EQ(p.alpha_m(0, 0), 3.0);
  EXPECT_EQ(p.alpha_s, tp::paper_teleoperation().alpha_s);  // not an axis key
  EXPECT_EQ(sweep::headline(s.command).column, 0U);
  EXPECT_EQ(sweep::value_columns(s.command)[sweep::headline(s.command).column], "max_delay");

  const auto sweep_with = [](const std::string& table) {
    return paper_with("[sweep]\ncommand = \"teleop doa\"\n" + table);
  };
  const std::string k_axis = "[[sweep.axis]]\nkeys = [\"controller.K_m\", \"controller.K_s\"]\n"
                             "values = [0.3]\n";
  EXPECT_NE(message_of(sweep_with("[[sweep.axis]]\nkey = \"controller.K_m\"\nkeys = "
                                  "[\"controller.K_s\"]\nvalues = [0.3]\n"))
                .find("one of them"),
            std::string::npos);
  EXPECT_NE(message_of(sweep_with("[[sweep.axis]]\nkeys = []\nvalues = [0.3]\n")).find("non-empty"),
            std::string::npos);
  EXPECT_NE(message_of(sweep_with("[[sweep.axis]]\nkeys = [\"controller.K_m\", \"controller.K_q\"]"
                                  "\nvalues = [0.3]\n"))
                .find("'controller.K_q' names no number"),
            std::string::npos);
  EXPECT_NE(message_of(sweep_with(k_axis + "[[sweep.axis]]\nkey = \"controller.K_s\"\nvalues = [0.3]\n"))
                .find("'controller.K_s' is set twice"),
            std::string::npos);
  EXPECT_NE(message_of(sweep_with("mark = [[0.3, 3.0]]\n" + k_axis)).find("1 coordinate"),
            std::string::npos);
  EXPECT_NE(message_of(sweep_with("mark = [0.3]\n" + k_axis)).find("sweep.mark"), std::string::npos);
}

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("delaylmi_sweep_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / name);
  return dir / name;
}

std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Everything of a row but its time.
std::string without_seconds(sweep::PointResult r) {
  r.seconds = 0;
  return sweep::csv_row(r);
}

TEST(SweepRun, ResultsDoNotDependOnTheNumberOfWorkersAndBadPointsDoNotStopIt) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(kDoaGrid), "t.toml");
  sweep::RunOptions one;
  one.jobs = 1;
  sweep::RunOptions three;
  three.jobs = 3;
  const sweep::RunSummary a = sweep::run_sweep(s, one);
  const sweep::RunSummary b = sweep::run_sweep(s, three);
  ASSERT_EQ(a.points.size(), 6U);
  ASSERT_EQ(b.points.size(), 6U);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(a.points[i].index, i);
    EXPECT_EQ(without_seconds(a.points[i]), without_seconds(b.points[i]));
  }
  // K_m = −0.3: the point's data are rejected with the parser's message; the others ran.
  EXPECT_EQ(a.points[0].status, sweep::PointStatus::kInvalidInput);
  EXPECT_NE(a.points[0].error.find("controller.K_m"), std::string::npos);
  EXPECT_FALSE(a.points[0].values[0].has_value());
  for (std::size_t i = 2; i < 6; ++i) {
    EXPECT_EQ(a.points[i].status, sweep::PointStatus::kOk) << a.points[i].error;
    EXPECT_EQ(a.points[i].sdps, 1);
  }
  // K_m = 0.3 (the paper's) is certified at 1 s with either α_m; K_m = 0.5 is not (the
  // analysis ran: no certificate, the solver's reason in the error column).
  for (std::size_t i = 2; i < 4; ++i) {
    ASSERT_TRUE(a.points[i].values[0].has_value());
    EXPECT_GT(*a.points[i].values[0], 1.7);  // δmax
    EXPECT_EQ(a.points[i].certificate, "proved");
  }
  EXPECT_EQ(a.points[4].certificate, "none");
  EXPECT_FALSE(a.points[4].error.empty());
}

TEST(SweepRun, ResumesFromTheResultsFileAndRepairsACutOffRow) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(kDoaGrid), "t.toml");
  const auto out = temp_path("resume.csv");
  sweep::RunOptions o;
  o.jobs = 2;
  o.out = out;
  o.max_points = 2;
  const sweep::RunSummary first = sweep::run_sweep(s, o);
  EXPECT_EQ(first.computed, 2U);
  EXPECT_EQ(lines_of(out).size(), 3U);  // header + 2 rows
  EXPECT_EQ(lines_of(out)[0], sweep::csv_header_line(s));
  // A crash in the middle of writing a row: the cut-off row is dropped and computed again.
  {
    std::ofstream append(out, std::ios::app);
    append << "4,0.5,2,ok,pro";
  }
  o.max_points = 0;
  const sweep::RunSummary second = sweep::run_sweep(s, o);
  EXPECT_EQ(second.skipped, 2U);
  EXPECT_EQ(second.computed, 4U);
  ASSERT_EQ(second.points.size(), 6U);
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 7U);
  for (const auto& l : lines) EXPECT_EQ(l.find("pro\n"), std::string::npos);
  // Read back, the file holds the same rows (to the bit) as a fresh run.
  const sweep::RunSummary fresh = sweep::run_sweep(s, sweep::RunOptions{});
  const std::vector<sweep::PointResult> back = sweep::read_results(s, out);
  ASSERT_EQ(back.size(), 6U);
  for (const auto& r : back) {
    EXPECT_EQ(without_seconds(r), without_seconds(fresh.points[r.index]));
  }
  // A third run has nothing left to do.
  const sweep::RunSummary third = sweep::run_sweep(s, o);
  EXPECT_EQ(third.computed, 0U);
  EXPECT_EQ(third.skipped, 6U);
}

TEST(SweepRun, RefusesAResultsFileOfAnotherSweepAndLeavesItAlone) {
  const sweep::SweepSpec s = sweep::parse_sweep(paper_with(kDoaGrid), "t.toml");
  const auto out = temp_path("other.csv");
  {
    std::ofstream f(out);
    f << "a,b,c\n1,2,3\n";
  }
  sweep::RunOptions o;
  o.out = out;
  EXPECT_THROW((void)sweep::run_sweep(s, o), std::invalid_argument);
  EXPECT_EQ(lines_of(out), (std::vector<std::string>{"a,b,c", "1,2,3"}));
}

}  // namespace
}  // namespace delaylmi

namespace delaylmi {
namespace {

// Example 1 of Seuret & Gouaisbaut (2015) with orders 0 and 1, over A[0][0] (an entry of a
// matrix) and the tolerance (2 is invalid: it must be < 1).
std::string delay_sweep() {
  std::string text(problems::delay_system::embedded_benchmark_toml("seuret2015_example1"));
  const std::string orders = "orders = [0, 1, 2, 3, 4]";
  const std::size_t at = text.find(orders);
  if (at != std::string::npos) text.replace(at, orders.size(), "orders = [0, 1]");
  return text + R"(
[sweep]
command = "delay"
[[sweep.axis]]
key = "system.A[0][0]"
values = [-2.0, -1.5]
[[sweep.axis]]
key = "analysis.tolerance"
values = [1e-3, 2.0]
)";
}

TEST(SweepDelay, SetsMatrixEntriesAndGivesTheSameRowsWhateverTheWorkers) {
  const sweep::SweepSpec s = sweep::parse_sweep(delay_sweep(), "d.toml");
  ASSERT_EQ(s.command, sweep::Command::kDelay);
  const problems::delay_system::DelaySystemProblem p = problems::delay_system::parse_delay_system(
      sweep::point_problem_text(s, s.coordinates(2)), "point");
  EXPECT_EQ(p.system.A(0, 0), -1.5);
  EXPECT_EQ(p.system.A(1, 1), -0.9);  // the other entries as written
  EXPECT_EQ(p.orders, (std::vector<int>{0, 1}));
  // Keys into arrays: an index out of range or a malformed one names no number.
  for (const char* bad : {"system.A[2][0]", "system.A[0]", "system.A[x][0]", "system.A[0][0"}) {
    std::string text = delay_sweep();
    text.replace(text.find("system.A[0][0]"), 14, bad);
    EXPECT_NE(message_of(text).find("names no number"), std::string::npos) << bad;
  }
  std::string with_verdict = delay_sweep();
  with_verdict.insert(with_verdict.find("command = \"delay\"\n") + 18, "verdict = \"numeric\"\n");
  EXPECT_NE(message_of(with_verdict).find("only for the teleop commands"), std::string::npos);

  sweep::RunOptions one;
  one.jobs = 1;
  sweep::RunOptions two;
  two.jobs = 2;
  const sweep::RunSummary a = sweep::run_sweep(s, one);
  const sweep::RunSummary b = sweep::run_sweep(s, two);
  ASSERT_EQ(a.points.size(), 4U);
  ASSERT_EQ(b.points.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(without_seconds(a.points[i]), without_seconds(b.points[i]));
  // The published system: order 1 certifies 6.059 (the exact margin 6.17258); tolerance 2 is
  // rejected by the reader, naming the key.
  const sweep::PointResult& paper = a.points[0];
  ASSERT_EQ(paper.status, sweep::PointStatus::kOk) << paper.error;
  EXPECT_EQ(sweep::value_columns(s.command)[0], "max_delay");
  ASSERT_TRUE(paper.values[0].has_value());
  EXPECT_NEAR(*paper.values[0], 6.059, 0.01);
  EXPECT_EQ(paper.values[2], std::optional<double>(1.0));  // the highest order
  ASSERT_TRUE(paper.values[3].has_value());
  EXPECT_NEAR(*paper.values[3], 6.1726, 1e-3);
  EXPECT_LT(*paper.values[0], *paper.values[3]);
  EXPECT_NE(paper.certificate, "none");
  EXPECT_GT(paper.sdps, 2);
  EXPECT_EQ(a.points[1].status, sweep::PointStatus::kInvalidInput);
  EXPECT_NE(a.points[1].error.find("tolerance"), std::string::npos);
  EXPECT_EQ(a.points[2].status, sweep::PointStatus::kOk) << a.points[2].error;
}

// The flexible arm's test case 1 (problems/flexarm/data/place_tc1.toml) over τf: the certified
// decay rate of its published gain ([check] k) at orders (2,1).
std::string place_sweep() {
  const std::filesystem::path f = std::filesystem::path(DELAYLMI_TEST_DATA_DIR) / ".." / ".." /
                                  "problems" / "flexarm" / "data" / "place_tc1.toml";
  std::ifstream in(f);
  std::stringstream text;
  text << in.rdbuf();
  return text.str() + R"(
[sweep]
command = "place"

[[sweep.axis]]
key = "feedback.tau_f"
values = [0.04, -1.0]
)";
}

TEST(SweepPlace, CertifiedDecayRateOfTheCheckGain) {
  const sweep::SweepSpec s = sweep::parse_sweep(place_sweep(), "place.toml");
  ASSERT_EQ(s.command, sweep::Command::kPlace);
  EXPECT_EQ(sweep::value_columns(s.command)[0], "certified_alpha");
  EXPECT_EQ(sweep::value_columns(s.command)[1], "alpha_proved");
  EXPECT_EQ(sweep::value_columns(s.command)[2], "alpha_numeric");
  EXPECT_EQ(sweep::value_columns(s.command)[6], "proved_margin");
  std::string with_verdict = place_sweep();
  with_verdict.insert(with_verdict.find("command = \"place\"\n") + 18, "verdict = \"numeric\"\n");
  const sweep::SweepSpec numeric = sweep::parse_sweep(with_verdict, "place.toml");
  EXPECT_TRUE(numeric.numeric_verdict);

  sweep::RunOptions one;
  one.jobs = 1;
  sweep::RunOptions two;
  two.jobs = 2;
  const sweep::RunSummary a = sweep::run_sweep(s, one);
  const sweep::RunSummary b = sweep::run_sweep(s, two);
  ASSERT_EQ(a.points.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(without_seconds(a.points[i]), without_seconds(b.points[i]));
  const sweep::PointResult& paper = a.points[0];
  ASSERT_EQ(paper.status, sweep::PointStatus::kOk) << paper.error;
  ASSERT_TRUE(paper.values[0].has_value()) << paper.error;
  EXPECT_GT(*paper.values[0], 0.0);  // the published gain is stabilising
  EXPECT_EQ(paper.values[1], paper.values[0]);  // decided on the proof
  ASSERT_TRUE(paper.values[2].has_value());
  EXPECT_LE(*paper.values[1], *paper.values[2]);  // proved ≤ numerically verified
  ASSERT_TRUE(paper.values[3].has_value());
  EXPECT_GT(*paper.values[3], *paper.values[0]);  // the bracket of the decay-rate search
  EXPECT_EQ(paper.values[4], std::optional<double>(2.0));
  EXPECT_EQ(paper.values[5], std::optional<double>(1.0));
  ASSERT_TRUE(paper.values[6].has_value());
  EXPECT_GT(*paper.values[6], 0.0);  // the proved margin at the bound
  EXPECT_EQ(paper.certificate, "proved");
  EXPECT_GT(paper.sdps, 2);
  EXPECT_EQ(a.points[1].status, sweep::PointStatus::kInvalidInput);
  EXPECT_NE(a.points[1].error.find("tau_f"), std::string::npos) << a.points[1].error;
}

}  // namespace
}  // namespace delaylmi
