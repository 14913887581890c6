#include "engine/lift_error_csv.h"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/resources.h"
#include "reference/input_error.h"
#include "reference/random_normal.h"

namespace coscad {

std::vector<DiscreteLiftError> lift_error_realisations(const Setup& setup, std::size_t realisations) {
  const std::uint64_t seed = setup.resolved.lift_error.spec.seed;
  std::vector<DiscreteLiftError> columns;
  for (std::size_t i = 0; i < realisations; ++i) {
    const std::uint64_t s = realisations > 1 ? realisation_seed(seed, i) : seed;
    columns.push_back(s == seed ? setup.excitation.knots : with_lift_error_seed(setup, s).excitation.knots);
  }
  return columns;
}

std::string lift_error_csv(const Case& c, const std::vector<DiscreteLiftError>& realisations) {
  const nlohmann::json cj = case_to_json(c);
  std::string out = std::string("# Lift-error realisations written by coscad lift-error ") + version() + "\n";
  out += "# mode " + to_string(c.lift_error.mode) + ", seed " + std::to_string(c.lift_error.spec.seed) + ", " +
         std::to_string(realisations.size()) + " realisation(s); case lift_error = " + cj["lift_error"].dump() + "\n";
  out += "# program motion " + c.model.program.motion + "; columns: cam angle (deg), lift error (m) per realisation\n";
  out += "cam_angle_deg";
  for (std::size_t i = 0; i < realisations.size(); ++i) out += ",lift_error_m_" + std::to_string(i + 1);
  out += "\n";
  for (std::size_t k = 0; k < realisations[0].angle_rad.size(); ++k) {
    out += format_number(std::round(realisations[0].angle_rad[k] * 180.0 / std::numbers::pi * 1e9) / 1e9);
    for (const DiscreteLiftError& e : realisations) out += "," + format_number(e.error_m[k]);
    out += "\n";
  }
  return out;
}

}  // namespace coscad
