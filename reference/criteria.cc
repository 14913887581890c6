#include "reference/criteria.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace coscad {
namespace {

// Running extremum that stays empty until it sees a value.
struct Extremum {
  std::optional<double> lo, hi;
  void add(double x) {
    lo = lo ? std::min(*lo, x) : x;
    hi = hi ? std::max(*hi, x) : x;
  }
};

struct SegmentKindStats {
  Extremum actual, theoretical;
  Extremum force_positive_accel, force_negative_accel, torque;
  std::optional<bool> jump;
};

// Running extremum that keeps the cam angle of its first sample.
struct ExtremumAt {
  std::optional<AtAngle> lo, hi;
  void add(double x, double cam_angle_deg) {
    if (!lo || x < lo->value) lo = AtAngle{x, cam_angle_deg};
    if (!hi || x > hi->value) hi = AtAngle{x, cam_angle_deg};
  }
};

std::optional<double> peak_deviation(const SegmentKindStats& s) {
  if (!s.actual.hi) return std::nullopt;
  return std::max(std::abs(*s.actual.hi - *s.theoretical.hi),
                  std::abs(*s.actual.lo - *s.theoretical.lo));
}

}  // namespace

Criteria compute_criteria(std::span<const SystemSample> cycle, const CamProgram& program,
                          double omega) {
  Criteria c;
  SegmentKindStats rise, ret;
  Extremum upper_dwell;
  double sum_sq = 0.0, speed_dev = 0.0;
  ExtremumAt force, stress, margin;
  // Each stroke's flanks: its samples before and after the one of its
  // largest theoretical speed |s'| w (docs/model.md section 12), which goes
  // by the sign of its own a_th. For a law this is the sign of a_th, which
  // changes once, at that speed; a fitted table's a_th also changes sign at
  // its rest ends by its rounding, which must not move those samples
  // between the classes. Samples are ordered by their angle from the
  // segment's start (the cycle's first sample, just short of 360 deg,
  // belongs to the end of the last segment).
  const std::vector<Segment>& segments = program.segments();
  auto from_start = [&](const SystemSample& s) { return wrap_angle(s.cam_angle_rad - segments[s.segment].start_rad); };
  std::vector<double> peak_speed(segments.size(), -1.0);
  std::vector<std::size_t> peak_sample(segments.size(), 0);
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const double v = std::abs(cycle[i].theoretical_velocity_m_per_s);
    if (v > peak_speed[cycle[i].segment]) peak_speed[cycle[i].segment] = v, peak_sample[cycle[i].segment] = i;
  }
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const SystemSample& s = cycle[i];
    const double angle_deg = wrap_angle(s.cam_angle_rad) * (180.0 / std::numbers::pi);
    force.add(s.contact_force_N, angle_deg);
    stress.add(s.contact_stress_Pa, angle_deg);
    if (const std::optional<double> m = s.spring_margin()) margin.add(*m, angle_deg);
    const double dev = s.follower_accel_m_per_s2 - s.theoretical_accel_m_per_s2;
    sum_sq += dev * dev;
    speed_dev = std::max(speed_dev, std::abs(s.cam_speed_rad_per_s - omega));
    const Segment& seg = program.segments()[s.segment];
    if (seg.kind == SegmentKind::dwell) {
      if (program.is_upper_dwell(s.segment)) upper_dwell.add(s.contact_force_N);
      continue;
    }
    SegmentKindStats& k = seg.kind == SegmentKind::rise ? rise : ret;
    k.actual.add(s.follower_accel_m_per_s2);
    k.theoretical.add(s.theoretical_accel_m_per_s2);
    k.torque.add(s.cam_torque_N_m);
    // The first flank accelerates the follower away from the base circle
    // on a rise (a_th > 0) and towards it on a return (a_th < 0).
    const double away = seg.kind == SegmentKind::rise ? 1.0 : -1.0;  // a_th's sign on the first flank
    const std::size_t peak = peak_sample[s.segment];
    const double at = from_start(s), peak_at = from_start(cycle[peak]);
    const bool first_flank = at < peak_at || (i == peak && away * s.theoretical_accel_m_per_s2 > 0.0);
    if (first_flank == (seg.kind == SegmentKind::rise)) k.force_positive_accel.add(s.contact_force_N);
    else k.force_negative_accel.add(s.contact_force_N);
    k.jump = k.jump.value_or(false) || s.vertical_force_N <= 0.0;
  }
  if (!cycle.empty()) c.rms_deviation_m_per_s2 = std::sqrt(sum_sq / cycle.size());
  c.speed_variation_pct = 100.0 * speed_dev / omega;
  c.peak_deviation_rise_m_per_s2 = peak_deviation(rise);
  c.peak_deviation_return_m_per_s2 = peak_deviation(ret);
  c.contact_force_rise_max_N = rise.force_positive_accel.hi;
  c.contact_force_rise_min_N = rise.force_negative_accel.lo;
  c.contact_force_upper_dwell_max_N = upper_dwell.hi;
  c.contact_force_return_max_N = ret.force_positive_accel.hi;
  c.contact_force_return_min_N = ret.force_negative_accel.lo;
  c.cam_torque_rise_max_N_m = rise.torque.hi;
  c.cam_torque_return_min_N_m = ret.torque.lo;
  c.jump_rise = rise.jump;
  c.jump_return = ret.jump;
  c.contact_force_max_N = force.hi;
  c.contact_force_min_N = force.lo;
  c.contact_stress_max_Pa = stress.hi;
  c.spring_margin_min = margin.lo;
  return c;
}

}  // namespace coscad
