#include "engine/jump_speed.h"

#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/flights.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

constexpr double kMaxSpeedRpm = 1e5;  // the speed_rpm key's upper bound
constexpr double kMinSpeedRpm = 1.0;

struct Trial {
  bool jumps = false;
  std::size_t segment = 0;
  std::string segment_kind;  // of the run's own program
  double lift_off_deg = 0.0;
};

// One run, judged by first_contact_loss (engine/flights.h): contact lost
// anywhere in the reported cycle, whether the solver located the lift-off
// (RK45, DOP853, CVODE; RK4 between its steps) or only the grid shows it.
Trial run_at(const Case& base, double rpm, std::size_t& count) {
  Case c = base;
  c.model.speed_rpm = rpm;
  const SimulationResult r = simulate_case(c);
  ++count;
  const std::optional<ContactLoss> loss = first_contact_loss(r);
  if (!loss) return {};
  // The segment's kind from the program the run was built on: a whole-cam
  // table's segments are found in the table, not listed in the case.
  return {true, loss->segment, segment_kind_name(r.program->segments().at(loss->segment).kind), loss->cam_angle_deg};
}

}  // namespace

namespace {

// Bisections of (lo, hi] left before it is narrower than the resolution.
std::size_t bisections_left(double lo, double hi, double resolution) {
  std::size_t k = 0;
  for (double w = hi - lo; w > resolution; w *= 0.5) ++k;
  return k;
}

}  // namespace

JumpOnset find_jump_onset(const Case& c, double resolution,
                          const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw_input_error("--resolution", "a speed resolution > 0 rpm", format_number(resolution));
  }
  JumpOnset out;
  const auto tell = [&](std::size_t left) {
    if (progress) progress(out.simulations, out.simulations + left);
  };
  double lo, hi;  // lo does not jump, hi does
  Trial at_hi{};
  Trial t = run_at(c, c.model.speed_rpm, out.simulations);
  tell(1);
  if (t.jumps) {
    hi = c.model.speed_rpm, at_hi = t;
    lo = hi / 1.1;
    while ((t = run_at(c, lo, out.simulations)), tell(1), t.jumps) {
      hi = lo, at_hi = t;
      if (lo <= kMinSpeedRpm) {  // jumps at any speed: the preload cannot hold it
        tell(0);
        out.found = true, out.onset_rpm = hi, out.no_jump_rpm = 0.0;
        out.segment = at_hi.segment, out.lift_off_deg = at_hi.lift_off_deg;
        out.segment_kind = at_hi.segment_kind;
        return out;
      }
      lo = std::max(kMinSpeedRpm, lo / 1.1);
    }
  } else {
    lo = c.model.speed_rpm;
    hi = std::min(kMaxSpeedRpm, lo * 1.1);
    while ((t = run_at(c, hi, out.simulations)), tell(1), !t.jumps) {
      if (hi >= kMaxSpeedRpm) {  // no jump below the largest speed
        tell(0);
        return out;
      }
      lo = hi;
      hi = std::min(kMaxSpeedRpm, hi * 1.1);
    }
    at_hi = t;
  }
  while (hi - lo > resolution) {
    const double mid = 0.5 * (lo + hi);
    t = run_at(c, mid, out.simulations);
    if (t.jumps) hi = mid, at_hi = t;
    else lo = mid;
    tell(bisections_left(lo, hi, resolution));
  }
  tell(0);
  out.found = true;
  out.onset_rpm = hi;
  out.no_jump_rpm = lo;
  out.segment = at_hi.segment;
  out.lift_off_deg = at_hi.lift_off_deg;
  out.segment_kind = at_hi.segment_kind;
  return out;
}

nlohmann::json jump_onset_to_json(const JumpOnset& j) {
  if (!j.found) return {{"found", false}, {"simulations", j.simulations}};
  return {{"found", true},
          {"onset_rpm", j.onset_rpm},
          {"no_jump_rpm", j.no_jump_rpm},
          {"segment", {{"index", j.segment + 1}, {"kind", j.segment_kind}}},
          {"lift_off_deg", j.lift_off_deg},
          {"simulations", j.simulations}};
}

}  // namespace coscad
