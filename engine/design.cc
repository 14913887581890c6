#include "engine/design.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/flights.h"
#include "engine/run.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

constexpr double kMaxCompressionM = 10.0;  // spring.initial_compression_m's upper bound
constexpr double kBracketGrowth = 1.25;
constexpr double kSmallestStartM = 1e-4;  // a start for a case without preload

Case with_spring(const Case& c, double compression_m, double stiffness) {
  Case out = c;
  out.model.spring.initial_compression_m = compression_m;
  out.model.spring.stiffness_N_per_m = stiffness;
  return out;
}

bool jumps_at(const Case& c, double rpm, std::size_t& count) {
  Case at = c;
  at.model.speed_rpm = rpm;
  ++count;
  return first_contact_loss(simulate_case(at)).has_value();
}

// The least compression (to the relative resolution) for which the run at
// rpm keeps contact: returns {least found not to jump, largest seen to jump}.
std::pair<double, double> least_compression(const Case& c, double stiffness, double rpm, double resolution,
                                            std::size_t& count) {
  double start = c.model.spring.initial_compression_m;
  if (!(start > 0.0)) start = kSmallestStartM;
  double lo = 0.0, hi = 0.0;  // lo jumps (or 0), hi holds
  if (jumps_at(with_spring(c, start, stiffness), rpm, count)) {
    lo = start, hi = start * kBracketGrowth;
    while (jumps_at(with_spring(c, hi, stiffness), rpm, count)) {
      if (hi >= kMaxCompressionM) {
        throw_input_error("--target-rpm", "a speed some preload up to 10 m of spring compression can hold",
                          format_number(rpm / 1.0) + " rpm (design speed)");
      }
      lo = hi, hi = std::min(kMaxCompressionM, hi * kBracketGrowth);
    }
  } else {
    hi = start, lo = start / kBracketGrowth;
    while (!jumps_at(with_spring(c, lo, stiffness), rpm, count)) {
      hi = lo, lo /= kBracketGrowth;
      if (lo < 1e-3 * kSmallestStartM) {
        if (!jumps_at(with_spring(c, 0.0, stiffness), rpm, count)) return {0.0, 0.0};
        lo = 0.0;
        break;
      }
    }
  }
  while (hi - lo > resolution * hi) {
    const double mid = 0.5 * (lo + hi);
    if (jumps_at(with_spring(c, mid, stiffness), rpm, count)) lo = mid;
    else hi = mid;
  }
  return {hi, lo};
}

struct AtTarget {
  double force = 0.0, stress = 0.0;
  std::optional<double> margin;
};

AtTarget at_target(const Case& c, std::size_t& count) {
  const SimulationResult r = simulate_case(c);
  ++count;
  AtTarget a;
  if (r.criteria.contact_force_max_N) a.force = r.criteria.contact_force_max_N->value;
  if (r.criteria.contact_stress_max_Pa) a.stress = r.criteria.contact_stress_max_Pa->value;
  if (r.criteria.spring_margin_min) a.margin = r.criteria.spring_margin_min->value;
  return a;
}

}  // namespace

SpringDesign design_spring(const Case& base, const SpringDesignOptions& o) {
  if (!(o.target_rpm > 0.0 && o.target_rpm <= 1e5)) {
    throw_input_error("--target-rpm", "a speed in (0, 100000] rpm", format_number(o.target_rpm));
  }
  if (!(o.margin >= 1.0 && o.margin <= 10.0)) {
    throw_input_error("--margin", "a margin against jump in [1, 10] (onset / target speed)", format_number(o.margin));
  }
  if (!(o.margin * o.target_rpm <= 1e5)) {
    throw_input_error("--margin", "margin x target at most 100000 rpm", format_number(o.margin * o.target_rpm) + " rpm");
  }
  check_case(base);
  Case c = base;
  c.model.speed_rpm = o.target_rpm;
  SpringDesign d;
  d.design_rpm = o.margin * o.target_rpm;
  double k = c.model.spring.stiffness_N_per_m;
  std::pair<double, double> best = least_compression(c, k, d.design_rpm, o.relative_resolution, d.simulations);
  if (o.rate) {
    // Golden section on log K for the smallest peak contact force at the
    // target speed, each K with its least preload.
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    constexpr int kIterations = 14;  // the bracket shrinks to 0.618^14 ~ 1e-3 of log(16)
    double a = std::log(k / 4.0), b = std::log(k * 4.0);
    auto peak = [&](double logk, std::pair<double, double>& comp) {
      comp = least_compression(c, std::exp(logk), d.design_rpm, o.relative_resolution, d.simulations);
      return at_target(with_spring(c, comp.first, std::exp(logk)), d.simulations).force;
    };
    std::pair<double, double> c1, c2;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = peak(x1, c1), f2 = peak(x2, c2);
    for (int i = 0; i < kIterations; ++i) {
      if (f1 < f2) b = x2, x2 = x1, f2 = f1, c2 = c1, x1 = b - g * (b - a), f1 = peak(x1, c1);
      else a = x1, x1 = x2, f1 = f2, c1 = c2, x2 = a + g * (b - a), f2 = peak(x2, c2);
    }
    if (f1 < f2) k = std::exp(x1), best = c1;
    else k = std::exp(x2), best = c2;
  }
  d.initial_compression_m = best.first;
  d.jumping_compression_m = best.second;
  d.stiffness_N_per_m = k;
  d.preload_N = k * best.first;
  const Case designed = with_spring(c, best.first, k);
  check_case(designed);
  const AtTarget a = at_target(designed, d.simulations);
  d.contact_force_max_N = a.force, d.contact_stress_max_Pa = a.stress, d.spring_margin_min = a.margin;
  d.onset = find_jump_onset(designed, o.onset_resolution_rpm);
  d.simulations += d.onset.simulations;
  return d;
}

nlohmann::json spring_design_to_json(const SpringDesign& d) {
  nlohmann::json j{{"spring.initial_compression_m", d.initial_compression_m},
                   {"spring.stiffness_N_per_m", d.stiffness_N_per_m},
                   {"preload_N", d.preload_N},
                   {"design_rpm", d.design_rpm},
                   {"jumping_initial_compression_m", d.jumping_compression_m},
                   {"onset", jump_onset_to_json(d.onset)},
                   {"at_target", {{"contact_force_max_N", d.contact_force_max_N},
                                  {"contact_stress_max_Pa", d.contact_stress_max_Pa}}},
                   {"simulations", d.simulations}};
  if (d.spring_margin_min) j["at_target"]["spring_margin_min"] = *d.spring_margin_min;
  return j;
}

namespace {

struct SpeedSpread {
  double variation_pct = 0.0, fluctuation = 0.0;
};

SpeedSpread spread_of(const SimulationResult& r) {
  const double w = r.derived.omega_rad_per_s;
  double lo = w, hi = w;
  for (const SystemSample& s : r.cycle) lo = std::min(lo, s.cam_speed_rad_per_s), hi = std::max(hi, s.cam_speed_rad_per_s);
  return {r.criteria.speed_variation_pct, (hi - lo) / w};
}

}  // namespace

FlywheelDesign design_flywheel(const Case& c, double fluctuation) {
  if (!(fluctuation > 0.0 && fluctuation < 1.0)) {
    throw_input_error("--fluctuation", "a coefficient of speed fluctuation (w_max - w_min) / w in (0, 1)",
                      format_number(fluctuation));
  }
  const SimulationResult r = simulate_case(c);
  FlywheelDesign d;
  d.fluctuation = fluctuation;
  d.omega_rad_per_s = r.derived.omega_rad_per_s;
  d.camshaft_inertia_kg_m2 = c.model.camshaft.inertia_kg_m2;
  // The samples are a uniform grid of the drive angle over one turn.
  const double dtheta = r.resolved.solver.output_step_deg * std::numbers::pi / 180.0;
  double mean = 0.0;
  for (const SystemSample& s : r.cycle) mean += s.cam_torque_N_m;
  mean /= static_cast<double>(r.cycle.size());
  double e = 0.0, e_lo = 0.0, e_hi = 0.0;
  for (std::size_t i = 1; i < r.cycle.size(); ++i) {
    e += 0.5 * (r.cycle[i - 1].cam_torque_N_m + r.cycle[i].cam_torque_N_m - 2.0 * mean) * dtheta;
    e_lo = std::min(e_lo, e), e_hi = std::max(e_hi, e);
  }
  d.mean_torque_N_m = mean;
  d.energy_J = e_hi - e_lo;
  d.required_inertia_kg_m2 = d.energy_J / (fluctuation * d.omega_rad_per_s * d.omega_rad_per_s);
  d.extra_inertia_kg_m2 = std::max(0.0, d.required_inertia_kg_m2 - d.camshaft_inertia_kg_m2);
  const SpeedSpread before = spread_of(r);
  d.speed_variation_pct_before = before.variation_pct, d.fluctuation_before = before.fluctuation;
  Case with = c;
  apply_case_value(with, "camshaft.inertia_kg_m2", CaseValue(d.camshaft_inertia_kg_m2 + d.extra_inertia_kg_m2),
                   "design flywheel");
  const SpeedSpread after = spread_of(simulate_case(with));
  d.speed_variation_pct_after = after.variation_pct, d.fluctuation_after = after.fluctuation;
  return d;
}

nlohmann::json flywheel_design_to_json(const FlywheelDesign& d) {
  return {{"fluctuation", d.fluctuation},
          {"omega_rad_per_s", d.omega_rad_per_s},
          {"mean_cam_torque_N_m", d.mean_torque_N_m},
          {"energy_excursion_J", d.energy_J},
          {"required_inertia_kg_m2", d.required_inertia_kg_m2},
          {"camshaft.inertia_kg_m2", d.camshaft_inertia_kg_m2},
          {"extra_inertia_kg_m2", d.extra_inertia_kg_m2},
          {"check", {{"speed_variation_pct_before", d.speed_variation_pct_before},
                     {"speed_variation_pct_after", d.speed_variation_pct_after},
                     {"fluctuation_before", d.fluctuation_before},
                     {"fluctuation_after", d.fluctuation_after},
                     {"within", d.fluctuation_after <= d.fluctuation}}}};
}

}  // namespace coscad
