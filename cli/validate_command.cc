// coscad validate and coscad compare: run checks (the validation suites, or
// another tool's results against the benchmark kit), print one row per
// check and the closing "N passed, N failed" line, optionally write JSON
// and the report. Exit 0 only when nothing failed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <unistd.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/report_figures.h"
#include "engine/output_file.h"
#include "reference/input_error.h"
#include "reports/benchmark_tables.h"
#include "reports/report.h"
#include "validation/benchmark_compare.h"
#include "validation/joint_suite.h"
#include "validation/run_cache.h"
#include "validation/table_suite.h"

namespace coscad::cli {
namespace {

// The commit of the source tree the binary was built from, read now.
std::string git_commit() {
  const std::string command = "git -C '" + std::string(COSCAD_SOURCE_DIR) + "' rev-parse HEAD 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return "unknown";
  char buf[128] = {0};
  std::string out = std::fgets(buf, sizeof buf, pipe) ? buf : "";
  ::pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

constexpr const char* kRunNotes =
    "Solver settings: each check's case is the basic data plus the settings of its spec (data/validation); "
    "Monte Carlo tables use seed 1 (realisation i takes a seed derived from it), 100 or 200 realisations "
    "as the spec says; figures with lift error use the case seed 1. The joint suite runs each family's cases over "
    "realisations with lift_error.seed 1 to N (200 unless --samples says otherwise), and draws its best "
    "realisation's figures with that realisation's seed.";

// Rows of one table; each explanation is printed once, under the table,
// and its rows refer to it by number.
void print_table(std::FILE* rows, const TableResult& t) {
  fmt::print(rows, "\n{} {}  [{}]\n", t.id, t.title, t.spec_file);
  std::vector<std::string> notes;
  for (const CheckResult& c : t.checks) {
    const std::string dev = c.relative_deviation ? fmt::format("{:+.2f} %", 100.0 * *c.relative_deviation) : "";
    const std::string tol = c.tolerance.reason.empty()
                                ? ""
                                : fmt::format("  tol {} ({})", describe_tolerance(c.tolerance), c.tolerance.reason);
    std::string why;
    if (!c.passed && !c.explanation.empty()) {
      auto it = std::find(notes.begin(), notes.end(), c.explanation);
      if (it == notes.end()) it = notes.insert(notes.end(), c.explanation);
      why = fmt::format("  [{}]", it - notes.begin() + 1);
    }
    fmt::print(rows, "{:<9} {:<44} {:<42} ref {:>8} ({})  got {:>9} {:>9}{}{}\n", verdict(c), c.id, c.quantity,
               c.reference, c.provenance, c.computed, dev, tol, why);
  }
  for (std::size_t i = 0; i < notes.size(); ++i) fmt::print(rows, "  [{}] {}\n", i + 1, notes[i]);
}

int print_and_report(const std::vector<TableResult>& tables, const std::vector<JointFamilyResult>& joint,
                     const std::string& json, const std::string& report_dir, ReportMetadata meta,
                     std::chrono::steady_clock::time_point start, bool timing,
                     const std::string& before_totals = "", const nlohmann::json& extra_json = {}) {
  // Rows go to stdout unless stdout carries the JSON.
  std::FILE* rows = json == "-" ? stderr : stdout;
  std::size_t passed = 0, failed = 0, explained = 0;
  std::vector<CheckResult> all;
  for (const TableResult& t : tables) {
    print_table(rows, t);
    for (const CheckResult& c : t.checks) {
      (c.passed ? passed : c.explained ? explained : failed) += 1;
      all.push_back(c);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // How long each table took (its own runs, made side by side with other
  // tables' on all cores, and its comparisons; a run an earlier table made
  // is shared, not counted again), after the rows, with the counts of the
  // shared runs; left out with --no-timing so that runs compare byte for
  // byte.
  const bool timed = timing && std::any_of(tables.begin(), tables.end(), [](const TableResult& t) { return t.seconds >= 0.0; });
  if (timed) {
    fmt::print(rows,
               "\nTime per table [s] (the table's own runs, made side by side with other tables' on all cores, "
               "and its comparisons; whole run {:.2f} s wall)\n",
               wall);
    for (const TableResult& t : tables) {
      if (t.seconds >= 0.0) fmt::print(rows, "  {:<12} {:8.2f}\n", t.id, t.seconds);
    }
    const SharedRunCounts n = shared_run_counts();
    fmt::print(rows, "Shared runs: {} simulate runs made for {} requests, {} Monte Carlo batches for {} requests\n",
               n.simulations_made, n.simulations_requested, n.montecarlo_made, n.montecarlo_requested);
  }
  if (!json.empty()) {
    nlohmann::json j{{"checks", checks_to_json(all)},
                     {"passed", passed},
                     {"failed", failed},
                     {"explained", explained}};
    if (!joint.empty()) j["joint"] = joint_to_json(joint);
    if (extra_json.is_object()) j.update(extra_json);
    if (timing) {
      j["wall_time_s"] = wall;
      nlohmann::json per_table = nlohmann::json::object();
      for (const TableResult& t : tables) {
        if (t.seconds >= 0.0) per_table[t.id] = t.seconds;
      }
      if (!per_table.empty()) j["table_seconds"] = per_table;
    }
    write_output(json, j.dump(2) + "\n");
  }
  if (!report_dir.empty()) {
    meta.wall_time_s = timing ? wall : -1.0;
    if (timed) {
      ReportTable per_table{"Time per table",
                            "Wall time in seconds of each table's own runs (made side by side with other "
                            "tables' on all cores) and comparisons; a run several tables read is made once, "
                            "for the first of them in this order, and shared.",
                            {"table", "seconds"},
                            {}};
      for (const TableResult& t : tables) {
        if (t.seconds >= 0.0) per_table.rows.push_back({t.id, fmt::format("{:.2f}", t.seconds)});
      }
      meta.intro_tables.push_back(std::move(per_table));
    }
    write_report(report_dir, tables, meta, joint);
    fmt::print(rows, "\nreport written to {}/report.html and {}/report.md\n", report_dir, report_dir);
  }
  if (!before_totals.empty()) fmt::print(rows, "\n{}", before_totals);
  // Explained values (a thesis figure not reproduced, with the reason in
  // its spec) are neither passes nor failures; the closing line, read by
  // CI tooling as "N passed, N failed, N skipped", counts them as skipped.
  if (explained) {
    fmt::print(rows, "\n{} explained: thesis values a spec explains the model does not reproduce (skipped below)\n",
               explained);
    fmt::print(rows, "\n{} passed, {} failed, {} skipped\n", passed, failed, explained);
  } else {
    fmt::print(rows, "\n{} passed, {} failed\n", passed, failed);
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace

int run_validate(const ValidateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // Progress goes to a terminal only, so CI logs stay quiet.
  const bool show_progress = ::isatty(STDERR_FILENO) != 0;
  const std::string data = o.data_dir.empty() ? default_data_dir() : o.data_dir;
  // The joint suite is its own suite, run only when named: it takes far
  // longer than the others together (README, Validation suites).
  std::vector<std::string> suites;
  bool joint_suite = false;
  for (const std::string& s : o.suites) {
    if (s == "joint") joint_suite = true;
    else suites.push_back(s);
  }
  if (o.samples && !joint_suite) {
    throw_input_error("--samples", "--suite joint beside it (realisations per joint family)",
                      "--samples " + std::to_string(o.samples) + " without --suite joint");
  }
  auto progress = [&](const std::string& t) {
    if (show_progress) fmt::print(stderr, "running {}\n", t);
  };
  std::vector<TableResult> tables;
  if (!joint_suite || !suites.empty()) tables = run_table_suites(data, suites, progress);
  std::vector<JointFamilyResult> joint;
  if (joint_suite) {
    joint = run_joint_suite(data, o.samples, progress);
    for (const JointFamilyResult& f : joint) {
      tables.push_back(TableResult{f.id, f.title, "joint", f.spec_file, {f.check}, f.seconds});
    }
  }
  ReportMetadata meta{COSCAD_VERSION, 0.0, "coscad validation report", git_commit(), kRunNotes, {}, {}, {}};
  if (!o.report_dir.empty()) {
    if (show_progress) fmt::print(stderr, "drawing the report's figures\n");
    std::vector<FigureRequest> extra;
    for (const JointFamilyResult& f : joint) {
      for (const JointFigureRequest& g : f.figures) extra.push_back({g.name, g.title, g.kind, g.settings});
    }
    meta.figures = make_report_figures(data, o.report_dir, meta.figures_problem, extra);
  }
  return print_and_report(tables, joint, o.json, o.report_dir, meta, start, !o.no_timing);
}

int run_compare(const CompareOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string bench = o.benchmark_dir.empty() ? default_data_dir() + "/benchmark" : o.benchmark_dir;
  const BenchmarkComparison cmp = compare_with_benchmark(bench, o.results_dir, o.require_all);
  ReportMetadata meta{COSCAD_VERSION, 0.0, "coscad benchmark comparison: " + o.results_dir,
                      git_commit(), "References: data/benchmark/README.md.", {}, {}, {}};
  meta.intro_tables = benchmark_report_tables(cmp, bench);
  const std::string text = benchmark_case_summary(cmp, o.require_all);
  return print_and_report(cmp.tables, {}, o.json, o.report_dir, meta, start, true, text,
                          benchmark_cases_json(cmp));
}

}  // namespace coscad::cli
