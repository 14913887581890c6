// One validation check: a computed quantity against a reference value with
// its provenance, under a named tolerance with its reason (house style:
// requirement -> case -> error -> tolerance -> verdict).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace coscad {

// Pass when |computed - reference| <= max(atol, rtol |reference|): the
// issues state acceptance as "within r % or a N, whichever is larger".
struct Tolerance {
  double rtol = 0.0;
  double atol = 0.0;
  std::string reason;
};

struct CheckResult {
  std::string id;          // e.g. "T6.3.3.rise_min_N"
  std::string suite;       // analytic, thesis, ...
  std::string quantity;    // JSON name of the computed value
  std::string provenance;  // thesis table and row, equation, or closed form
  std::string reference;   // the reference value as text
  std::string computed;    // the computed value as text ("missing" if absent)
  std::optional<double> relative_deviation;
  // Band checks (a thesis draw against Monte Carlo realisations): the
  // 2.5-97.5 % band, the median and the thesis value's percentile among
  // the realisations (ties counted half).
  std::optional<double> percentile, band_low, band_high, median;
  Tolerance tolerance;
  bool passed = false;
  // A value outside its Monte Carlo band that the spec explains (a single
  // thesis draw in a tail, or a documented modelling difference): neither
  // passed nor failed; counted as skipped, with the explanation shown.
  bool explained = false;
  std::string explanation;
};

// "pass", "fail" or "explained".
std::string verdict(const CheckResult& c);

// Order of names with numbers in them, digit runs compared as numbers:
// "table_6_2" before "table_6_10", "T6.2" before "T6.10".
bool natural_less(const std::string& a, const std::string& b);

bool within(double computed, double reference, const Tolerance& t);
std::string describe_tolerance(const Tolerance& t);

nlohmann::json checks_to_json(const std::vector<CheckResult>& checks);

}  // namespace coscad
