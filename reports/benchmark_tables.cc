#include "reports/benchmark_tables.h"

#include <fstream>
#include <optional>

#include "reports/printf_string.h"

namespace coscad {
namespace {

[[gnu::format(printf, 2, 0)]] std::string optional_number(const std::optional<double>& v, const char* format) {
  return v ? printf_string(format, *v) : "";
}

}  // namespace

std::vector<ReportTable> benchmark_report_tables(const BenchmarkComparison& cmp, const std::string& bench) {
  ReportTable summary{"Summary per case",
                      "Largest deviation: the largest |relative deviation| of a check; share of tolerance: the "
                      "largest |difference| over the difference allowed (1 or more fails). Criteria are scored on "
                      "the kit grid when the trace is on it, otherwise against the dense-output extrema.",
                      {"case", "verdict", "passed", "failed", "largest deviation", "largest share of tolerance",
                       "criteria scored on"},
                      {}};
  ReportTable cost{"Accuracy and cost",
                   "Cost as submitted (CPU or wall time, steps, right-hand-side evaluations); coscad's rows are "
                   "the kit's baseline on the machine that made the references (data/benchmark/reference/baseline.json).",
                   {"case", "solution", "largest share of tolerance", "time s", "steps", "rhs evaluations"},
                   {}};
  nlohmann::json baseline;
  if (std::ifstream in(bench + "/reference/baseline.json"); in) {
    try {
      baseline = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error&) {
      baseline = nullptr;
    }
  }
  for (const BenchmarkCaseSummary& s : cmp.cases) {
    const std::string verdict = !s.submitted ? "not submitted" : s.failed ? "FAIL" : "pass";
    summary.rows.push_back({s.name, verdict, s.submitted ? std::to_string(s.passed) : "",
                            s.submitted ? std::to_string(s.failed) : "",
                            s.largest_deviation ? printf_string("%.3g %%", 100.0 * *s.largest_deviation) : "",
                            optional_number(s.largest_tolerance_share, "%.3g"), s.sampling});
    if (s.submitted) {
      cost.rows.push_back({s.name, "submission", optional_number(s.largest_tolerance_share, "%.3g"),
                           optional_number(s.cpu_time_s, "%.3g"), optional_number(s.steps, "%.0f"),
                           optional_number(s.rhs_evaluations, "%.0f")});
    }
    if (s.submitted && baseline.is_object() && baseline.contains(s.name)) {
      for (const auto& item : baseline[s.name].items()) {
        const std::string solution = item.key();
        const auto& b = item.value();  // a reference a lambda can capture (clang 14: not a structured binding)
        auto num = [&](const char* k) -> std::optional<double> {
          if (b.contains(k) && b[k].is_number()) return b[k].get<double>();
          return std::nullopt;
        };
        cost.rows.push_back({s.name, "coscad " + solution, optional_number(num("largest_tolerance_share"), "%.3g"),
                             optional_number(num("wall_time_s"), "%.3g"), optional_number(num("steps"), "%.0f"),
                             optional_number(num("rhs_evaluations"), "%.0f")});
      }
    }
  }
  std::vector<ReportTable> out = {summary, cost};
  ReportTable tiers{"Summary per tier",
                    "Cases of the tier in the kit, submitted, passed and failed; the worst share of tolerance over "
                    "the tier's submitted cases (and its case); cost summed over the cases that report it.",
                    {"tier", "cases", "submitted", "passed", "failed", "worst share of tolerance", "worst case",
                     "time s", "steps", "rhs evaluations"},
                    {}};
  for (const BenchmarkTierSummary& t : cmp.tiers) {
    tiers.rows.push_back({t.tier, std::to_string(t.cases), std::to_string(t.submitted), std::to_string(t.passed),
                          std::to_string(t.failed), optional_number(t.largest_tolerance_share, "%.3g"),
                          t.worst_case, optional_number(t.cpu_time_s, "%.3g"), optional_number(t.steps, "%.0f"),
                          optional_number(t.rhs_evaluations, "%.0f")});
  }
  out.push_back(tiers);
  // One table per tier with submitted cases: its cases, and what each
  // submission left out.
  for (const BenchmarkTierSummary& t : cmp.tiers) {
    if (!t.submitted) continue;
    ReportTable table{"Tier " + t.tier,
                      "The tier's cases: verdict, checks passed and failed, largest share of tolerance, cost as "
                      "submitted, and the quantities the reference has that the submission did not give.",
                      {"case", "verdict", "passed", "failed", "largest share of tolerance", "time s", "steps",
                       "rhs evaluations", "not submitted"},
                      {}};
    for (const BenchmarkCaseSummary& s : cmp.cases) {
      if (s.tier != t.tier) continue;
      std::string missing;
      for (const std::string& q : s.not_submitted) missing += (missing.empty() ? "" : ", ") + q;
      table.rows.push_back({s.name, !s.submitted ? "not submitted" : s.failed ? "FAIL" : "pass",
                            s.submitted ? std::to_string(s.passed) : "", s.submitted ? std::to_string(s.failed) : "",
                            optional_number(s.largest_tolerance_share, "%.3g"), optional_number(s.cpu_time_s, "%.3g"),
                            optional_number(s.steps, "%.0f"), optional_number(s.rhs_evaluations, "%.0f"), missing});
    }
    out.push_back(table);
  }
  return out;
}


std::string benchmark_case_summary(const BenchmarkComparison& cmp, bool require_all) {
  std::string text = "case summary:\n";
  std::size_t missing = 0;
  for (const BenchmarkCaseSummary& s : cmp.cases) {
    if (!s.submitted) ++missing;
    const std::string verdict =
        !s.submitted ? (require_all ? "not submitted (fails: --require-all)" : "not submitted")
                     : printf_string("%zu passed, %zu failed, largest share of tolerance %s", s.passed, s.failed,
                                     optional_number(s.largest_tolerance_share, "%.3g").c_str());
    text += printf_string("  %-28s %s\n", s.name.c_str(), verdict.c_str());
  }
  if (missing) text += printf_string("%zu of %zu cases not submitted\n", missing, cmp.cases.size());
  // One table per tier: its totals, then its submitted cases with the
  // quantities each left out.
  text += "tier summary:\n";
  text += printf_string("  %-12s %5s %9s %6s %6s %10s  %-30s %9s %10s %10s\n", "tier", "cases", "submitted",
                        "passed", "failed", "worst", "worst case", "time s", "steps", "rhs evals");
  for (const BenchmarkTierSummary& t : cmp.tiers) {
    text += printf_string("  %-12s %5zu %9zu %6zu %6zu %10s  %-30s %9s %10s %10s\n", t.tier.c_str(), t.cases,
                          t.submitted, t.passed, t.failed, optional_number(t.largest_tolerance_share, "%.3g").c_str(),
                          t.worst_case.c_str(), optional_number(t.cpu_time_s, "%.3g").c_str(),
                          optional_number(t.steps, "%.0f").c_str(), optional_number(t.rhs_evaluations, "%.0f").c_str());
  }
  for (const BenchmarkTierSummary& t : cmp.tiers) {
    if (!t.submitted) continue;
    text += printf_string("tier %s: %zu of %zu cases submitted, %zu passed, %zu failed\n", t.tier.c_str(),
                          t.submitted, t.cases, t.passed, t.failed);
    for (const BenchmarkCaseSummary& s : cmp.cases) {
      if (s.tier != t.tier || !s.submitted) continue;
      std::string missing;
      for (const std::string& q : s.not_submitted) missing += (missing.empty() ? "" : ", ") + q;
      text += printf_string("  %-32s %s, largest share of tolerance %s%s\n", s.name.c_str(),
                            s.failed ? "FAIL" : "pass", optional_number(s.largest_tolerance_share, "%.3g").c_str(),
                            missing.empty() ? "" : ("; not submitted: " + missing).c_str());
    }
  }
  return text;
}

nlohmann::json benchmark_cases_json(const BenchmarkComparison& cmp) {
  std::size_t missing = 0;
  nlohmann::json cases = nlohmann::json::array();
  for (const BenchmarkCaseSummary& s : cmp.cases) {
    nlohmann::json c{{"name", s.name}, {"submitted", s.submitted}, {"tier", s.tier}};
    if (s.submitted && !s.not_submitted.empty()) c["not_submitted_quantities"] = s.not_submitted;
    if (s.submitted) {
      c["passed"] = s.passed;
      c["failed"] = s.failed;
      c["sampling"] = s.sampling;
      if (s.largest_deviation) c["largest_deviation"] = *s.largest_deviation;
      if (s.largest_tolerance_share) c["largest_tolerance_share"] = *s.largest_tolerance_share;
      nlohmann::json cost = nlohmann::json::object();
      if (s.cpu_time_s) cost["cpu_time_s"] = *s.cpu_time_s;
      if (s.steps) cost["steps"] = *s.steps;
      if (s.rhs_evaluations) cost["rhs_evaluations"] = *s.rhs_evaluations;
      if (!cost.empty()) c["cost"] = cost;
    }
    if (!s.submitted) ++missing;
    cases.push_back(c);
  }
  nlohmann::json tiers = nlohmann::json::array();
  for (const BenchmarkTierSummary& t : cmp.tiers) {
    nlohmann::json j{{"tier", t.tier},         {"cases", t.cases},   {"submitted", t.submitted},
                     {"passed", t.passed},     {"failed", t.failed}};
    if (t.largest_tolerance_share) {
      j["largest_tolerance_share"] = *t.largest_tolerance_share;
      j["worst_case"] = t.worst_case;
    }
    nlohmann::json cost = nlohmann::json::object();
    if (t.cpu_time_s) cost["cpu_time_s"] = *t.cpu_time_s;
    if (t.steps) cost["steps"] = *t.steps;
    if (t.rhs_evaluations) cost["rhs_evaluations"] = *t.rhs_evaluations;
    if (!cost.empty()) j["cost"] = cost;
    tiers.push_back(j);
  }
  return {{"cases", cases}, {"not_submitted", missing}, {"tiers", tiers}};
}

}  // namespace coscad
