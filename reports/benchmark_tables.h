// coscad compare's results as tables and text: the report's per-case
// summary and accuracy-and-cost table, the per-case lines printed before
// the closing line, and the per-case JSON. Reads the comparison (and the
// kit's baseline.json); never calls the model.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/report.h"
#include "validation/benchmark_compare.h"

namespace coscad {

// The per-case summary and the accuracy-and-cost table (IFToMM benchmark
// style: the submission beside coscad's own solvers, BENCH/reference/baseline.json),
// the summary per tier, and one table per tier with submitted cases.
std::vector<ReportTable> benchmark_report_tables(const BenchmarkComparison& cmp, const std::string& bench);

// "case summary:" and one line per case; `require_all`: a case not
// submitted fails; then "tier summary:", one row per tier, and per tier
// with submitted cases its cases with the quantities they left out.
std::string benchmark_case_summary(const BenchmarkComparison& cmp, bool require_all);

// {"cases": [{"name", "submitted", "tier", "passed", "failed",
// "largest_deviation", "largest_tolerance_share", "sampling", "cost",
// "not_submitted_quantities"}], "not_submitted": N, "tiers": [{"tier",
// "cases", "submitted", "passed", "failed", "largest_tolerance_share",
// "worst_case", "cost"}]}; absent numbers are left out.
nlohmann::json benchmark_cases_json(const BenchmarkComparison& cmp);

}  // namespace coscad
