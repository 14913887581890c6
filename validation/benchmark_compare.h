// Scoring another cam tool against the benchmark kit (data/benchmark/,
// format in its README.md): for each case, the tool's per-angle traces and
// criteria against coscad's reference outputs.
//
// Traces (follower acceleration, contact force, cam torque) are taken at
// the reference's drive angles by linear interpolation of the submitted
// trace; the RMS and maximum of the difference are compared with the
// reference trace's largest magnitude. Criteria are compared one by one:
// with the reference's grid criteria (maxima over the kit's 0.1 degree
// samples) when the submitted trace is on that grid, otherwise with the
// grid-independent extrema (located on a 0.001 degree dense output), which
// any finer grid approaches; a submission's own "extrema" object is always
// compared with the extrema. Every comparison is a CheckResult, so the
// report and the exit status work as for validate. The sampling and the
// extrema are defined in docs/model.md section 12.1.
//
// Each reference names its tier (data/benchmark/README.md, "Tiers"):
// `full` (the seven-degree-of-freedom model), `one_mass` and `two_mass`
// (the reduced models: scored as the full tier where the reference has the
// quantity, plus the flights, the separation speed and the residual
// vibration), and `kinematics` (the program and the cam's geometry: each
// submitted column's RMS and largest difference against the reference's
// scale). A reduced or kinematic submission may give any subset of the
// quantities; what it omits is listed as not submitted, not failed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "validation/table_suite.h"

namespace coscad {

// The kit's tolerances (data/benchmark/README.md gives each reason; each is
// at least 10 times the reference's estimated numerical uncertainty,
// tests/test_benchmark_kit.cc).
struct BenchmarkTolerances {
  Tolerance trace_rms, trace_max, force, rms_deviation, exact, derived;
  double zero_force_atol_N;  // where the reference force is 0 (contact lost)
  // Reduced tiers: the flights of the reported cycle, flight by flight.
  Tolerance lift_off_angle, flight_duration, separation_max, recontact_velocity;
  Tolerance separation_speed;                        // coscad jump-speed's onset_rpm
  Tolerance vibration_amplitude, vibration_frequency;  // on the dwell after the rise
  // Kinematic tier: per column, against the reference column's largest |value|.
  Tolerance kinematic_rms, kinematic_max;
};
const BenchmarkTolerances& benchmark_tolerances();

// One case of a comparison, for the summary and the cost table.
struct BenchmarkCaseSummary {
  std::string name;
  std::string tier;                          // the reference's: full, one_mass, two_mass, kinematics
  std::vector<std::string> not_submitted;    // quantities the reference has and the submission omits
  bool submitted = false;
  std::size_t passed = 0, failed = 0;
  std::optional<double> largest_deviation;       // largest |relative deviation| over the checks
  std::optional<double> largest_tolerance_share; // largest |difference| / allowed difference
  std::string sampling;                          // "kit grid" or "extrema"
  std::optional<double> cpu_time_s, steps, rhs_evaluations;  // as submitted
};

// One tier of the kit: its cases, how many were submitted and passed, the
// worst share of tolerance (and its case) and the cost summed over the
// submitted cases that report it.
struct BenchmarkTierSummary {
  std::string tier;
  std::size_t cases = 0, submitted = 0, passed = 0, failed = 0;
  std::optional<double> largest_tolerance_share;
  std::string worst_case;
  std::optional<double> cpu_time_s, steps, rhs_evaluations;
};

struct BenchmarkComparison {
  std::vector<TableResult> tables;           // one per scored case (id = case name)
  std::vector<BenchmarkCaseSummary> cases;   // every case of the kit, in name order
  std::vector<BenchmarkTierSummary> tiers;   // full, one_mass, two_mass, kinematics (those with cases)
};

// The kit's tiers in the order they are reported.
const std::vector<std::string>& benchmark_tiers();

// Scores the cases with a NAME.csv or NAME.json in `results_dir`; the others
// are "not submitted" and fail only with `require_all`. Throws InputError
// for a missing benchmark or results folder; a missing or malformed file of
// a submitted case fails that case's checks with the file, line and reason.
BenchmarkComparison compare_with_benchmark(const std::string& benchmark_dir, const std::string& results_dir,
                                           bool require_all = false);

}  // namespace coscad
