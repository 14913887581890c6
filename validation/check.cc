#include "validation/check.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "reference/input_error.h"

namespace coscad {

bool within(double computed, double reference, const Tolerance& t) {
  return std::isfinite(computed) &&
         std::abs(computed - reference) <= std::max(t.atol, t.rtol * std::abs(reference));
}

std::string describe_tolerance(const Tolerance& t) {
  std::string s;
  if (t.rtol > 0.0) s = format_number(t.rtol * 100.0) + " %";
  if (t.atol > 0.0) s += (s.empty() ? "" : " or ") + format_number(t.atol);
  return s.empty() ? "exact" : s;
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Without leading zeros a longer run is the larger number.
      std::string x = a.substr(i, ie - i), y = b.substr(j, je - j);
      x.erase(0, std::min(x.find_first_not_of('0'), x.size()));
      y.erase(0, std::min(y.find_first_not_of('0'), y.size()));
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::string verdict(const CheckResult& c) {
  return c.passed ? "pass" : (c.explained ? "explained" : "fail");
}

nlohmann::json checks_to_json(const std::vector<CheckResult>& checks) {
  nlohmann::json a = nlohmann::json::array();
  for (const CheckResult& c : checks) {
    nlohmann::json j{{"id", c.id},
                     {"suite", c.suite},
                     {"quantity", c.quantity},
                     {"provenance", c.provenance},
                     {"reference", c.reference},
                     {"computed", c.computed},
                     {"tolerance", {{"rtol", c.tolerance.rtol}, {"atol", c.tolerance.atol},
                                    {"reason", c.tolerance.reason}}},
                     {"verdict", verdict(c)}};
    if (c.explained) j["explanation"] = c.explanation;
    if (c.relative_deviation) j["relative_deviation"] = *c.relative_deviation;
    if (c.percentile) j["percentile"] = *c.percentile;
    if (c.band_low && c.band_high) j["band"] = {{"p2.5", *c.band_low}, {"p97.5", *c.band_high}};
    if (c.median) j["median"] = *c.median;
    a.push_back(j);
  }
  return a;
}

}  // namespace coscad
