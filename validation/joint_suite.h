// The joint suite (`coscad validate --suite joint`): the thesis ran one
// simulated lift-error realisation through many tables at once, so the
// values of those tables are one joint draw, not independent ones. A family
// (data/validation/joint/*.toml) names the statistical specs whose values
// share one realisation; every distinct case of their rows is run over the
// same N realisations (realisation i takes lift_error.seed = seed + i in
// every case, so `coscad simulate --set lift_error.seed=K` runs any of them
// again), and the family is tested as a whole:
//  - the best-matching realisation, the one nearest the thesis, with its
//    value-by-value deviations;
//  - consistency: the thesis's distance to its nearest realisation against
//    the distances of each realisation to its nearest other one (leave one
//    out). The check passes when the thesis's percentile in that
//    distribution is below 95: the thesis is then as close to one of our
//    draws as our draws are to each other. (The thesis has N candidates,
//    a realisation N - 1: one candidate in 200 more, a slight advantage
//    for the thesis that the test accepts.)
// The distance between a set of values x and a reference set r is
//   D(x, r) = sum over the family's values of min(|x_v - r_v| / |r_v|, 1)^2
// (a value equal to its reference counts 0; any other against a reference
// 0 counts 1; a value missing from a realisation counts 1). Realisations'
// values are rounded to the decimals the thesis prints for that value, so
// they are compared as the thesis's were printed. Specified in
// docs/model.md section 15.1.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "validation/check.h"

namespace coscad {

// One thesis value of a family, with the best realisation's value.
struct JointValue {
  std::string id;          // "T6.21.rpm1900.rise_max_N"
  std::string quantity;    // criteria name, "contact_force_N.rise_max"
  std::string reference;   // the thesis value as printed
  double thesis = 0.0;
  int decimals = 0;        // printed decimals
  std::string also;        // ids of the same printed value of the same run in other tables
  double best = 0.0;       // the best realisation's value (NaN: missing)
  double deviation = 0.0;  // capped relative deviation of best from the thesis, signed
};

struct JointFigureRequest {
  std::string name, title, kind;
  std::vector<std::string> settings;  // with the best realisation's seed
  std::string thesis;                 // the thesis's description of its own figure, shown beside
};

struct JointFamilyResult {
  std::string id;         // "J.basic"
  std::string title;
  std::string spec_file;  // relative to data/validation/
  std::string why;        // which tables share one realisation, and why
  std::vector<std::string> tables;  // the table ids of the family
  std::size_t samples = 0, cases = 0;
  std::uint64_t seed = 1;
  std::vector<JointValue> values;
  std::size_t best_index = 0;
  std::uint64_t best_seed = 0;  // lift_error.seed of the best realisation
  double thesis_distance = 0.0;
  double median_distance = 0.0, p95_distance = 0.0;  // of the leave-one-out distances
  double percentile = 0.0;  // of the thesis distance among the leave-one-out ones
  std::size_t within_10_percent = 0;
  CheckResult check;  // the consistency line (passed when percentile < 95)
  std::vector<JointFigureRequest> figures;
  double seconds = -1.0;  // wall time of the family's runs and tests
};

// Capped relative deviation min(|x - ref| / |ref|, 1), signed as x - ref;
// 0 when x == ref, +-1 against ref == 0, 1 for a NaN x.
double capped_relative_deviation(double x, double ref);

// D(values, reference) as defined above.
double joint_distance(const std::vector<double>& values, const std::vector<double>& reference);

struct JointDistances {
  std::size_t nearest = 0;  // index of the realisation nearest the thesis
  double thesis_distance = 0.0;
  std::vector<double> leave_one_out;  // per realisation, to its nearest other one
  double percentile = 0.0;            // of thesis_distance among leave_one_out, ties half
};

// realisations[r][v]: value v of realisation r (NaN where missing); at
// least two realisations, each as long as `thesis`.
JointDistances joint_distances(const std::vector<double>& thesis, const std::vector<std::vector<double>>& realisations);

// Scores a family's values: columns[v][r] is value v of realisation r. Sets
// out's distances, percentile, median and p95 of the leave-one-out
// distances, the best realisation (out.seed + its index) and each value's
// best and deviation, moves `values` into out.values, and returns the
// distances with the realisations as rows (realisations[r][v]).
struct JointScore {
  JointDistances distances;
  std::vector<std::vector<double>> realisations;
};
JointScore score_joint_family(std::vector<JointValue> values, const std::vector<std::vector<double>>& columns,
                              JointFamilyResult& out);

// Runs every family in `data_dir`/validation/joint; `samples` > 0
// overrides the families' N. `progress` (may be empty) is told each family
// and case. Throws InputError for a malformed family or table.
std::vector<JointFamilyResult> run_joint_suite(const std::string& data_dir, std::size_t samples,
                                               const std::function<void(const std::string&)>& progress);

// JSON of `coscad validate --json` under "joint": per family its id,
// tables, samples, seed, the consistency numbers and the best realisation
// value by value.
nlohmann::json joint_to_json(const std::vector<JointFamilyResult>& families);

}  // namespace coscad
