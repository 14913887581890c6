#include "reference/theoretical_characteristics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reference/rigid_kinematics.h"

namespace coscad {

TheoreticalMaxima theoretical_maxima(const CamFollowerSystem& sys, double step_deg) {
  const DerivedProperties& d = sys.derived();
  const double w = d.omega_rad_per_s;
  const double krs = sys.parameters().spring.stiffness_N_per_m;
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  TheoreticalMaxima m{0.0, 0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < n; ++k) {  // the cycle is periodic: 360 deg is 0 deg
    const double theta = k * step_deg * std::numbers::pi / 180.0;
    const LiftValues l = sys.program().at(theta);
    m.velocity_m_per_s = std::max(m.velocity_m_per_s, std::abs(l.ds) * w);
    m.acceleration_m_per_s2 = std::max(m.acceleration_m_per_s2, std::abs(l.d2s) * w * w);
    m.pressure_angle_deg =
        std::max(m.pressure_angle_deg, std::abs(pressure_angle(d.geometry, l)) * 180.0 / std::numbers::pi);
    m.cam_torque_N_m = std::max(m.cam_torque_N_m, std::abs((d.preload_N + krs * l.s) * l.ds));
    m.jerk_m_per_s3 = std::max(m.jerk_m_per_s3, std::abs(l.d3s) * (w * w * w));
  }
  return m;
}

namespace {

// The segment's own law at theta (its closed interval: at its ends the
// one-sided values), as CamProgram::at evaluates it inside the segment.
LiftValues segment_at(const Segment& g, double theta) {
  if (g.table) return table_curve_at(*g.table, theta);
  if (!g.law) return {g.start_level_m, 0.0, 0.0, 0.0};
  const double beta = g.end_rad - g.start_rad;
  const double h = g.kind == SegmentKind::rise ? g.travel_m : -g.travel_m;
  const double u = std::clamp((theta - g.start_rad) * (1.0 / beta), 0.0, 1.0);
  const MotionValues m = g.law->at(u);
  return {g.start_level_m + h * m.s, m.v * (h / beta), m.a * (h / (beta * beta)), m.j * (h / (beta * beta * beta))};
}

// Running signed extremum keeping the angle where it is first reached.
struct Running {
  bool empty = true;
  SignedExtrema e{};
  void add(double value, double deg) {
    const double x = value + 0.0;  // -0 (a return's velocity at rest) reads as 0
    if (empty || x > e.max.value) e.max = {x, deg};
    if (empty || x < e.min.value) e.min = {x, deg};
    empty = false;
  }
};

// theta in degrees, rounded to 1e-9 deg (30 deg, not the 29.999999999999996
// of its round trip through radians).
double degrees(double theta_rad) { return std::round(theta_rad * (180.0 / std::numbers::pi) * 1e9) / 1e9; }

}  // namespace

std::vector<SegmentExtrema> segment_extrema(const CamFollowerSystem& sys, double step_deg) {
  const double w = sys.derived().omega_rad_per_s;
  const double deg = 180.0 / std::numbers::pi;
  std::vector<SegmentExtrema> out;
  const std::vector<Segment>& segments = sys.program().segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& g = segments[i];
    const double width_deg = (g.end_rad - g.start_rad) * deg;
    // The fewest equal intervals no wider than step_deg (with a relative
    // slack, so that a width of a whole number of steps is not split once more).
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(width_deg / step_deg * (1.0 - 1e-12))));
    Running s, v, a, j;
    for (std::size_t k = 0; k <= n; ++k) {
      const double theta =
          k == n ? g.end_rad : g.start_rad + (g.end_rad - g.start_rad) * static_cast<double>(k) / static_cast<double>(n);
      const LiftValues l = segment_at(g, theta);
      const double at_deg = degrees(theta);
      s.add(l.s, at_deg);
      v.add(l.ds * w, at_deg);
      a.add(l.d2s * (w * w), at_deg);
      j.add(l.d3s * (w * w * w), at_deg);
    }
    out.push_back({i, g.kind, degrees(g.start_rad), degrees(g.end_rad), s.e, v.e, a.e, j.e});
  }
  return out;
}

RigidFollowerMargins rigid_follower_margins(const CamFollowerSystem& sys, double step_deg) {
  const DerivedProperties& d = sys.derived();
  const CamGeometry& geo = d.geometry;
  RigidFollowerMargins out{};
  // On the base circle at rest: F_v = F_p, tan(phi) = -e / y0.
  const double tan_base = -geo.offset_m / geo.y0_m;
  out.contact_stress_preload_Pa =
      hertz_contact_stress_Pa(d.contact, d.preload_N * std::sqrt(1.0 + tan_base * tan_base), geo.base_radius_m);
  const double m_e = rigid_moving_mass_kg(sys);
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  for (int k = 0; k < n; ++k) {
    const double theta = k * step_deg * std::numbers::pi / 180.0;
    const double at_deg = k * step_deg;
    const RigidFollower r = rigid_follower(sys, m_e, theta, sys.program().at(theta));
    if (!out.contact_stress_max_Pa || r.contact_stress_Pa > out.contact_stress_max_Pa->value) {
      out.contact_stress_max_Pa = AtAngle{r.contact_stress_Pa, at_deg};
    }
    if (r.spring_required_force_N > 0.0) {
      const double margin = r.spring_force_N / r.spring_required_force_N;
      if (!out.spring_margin_min || margin < out.spring_margin_min->value) out.spring_margin_min = AtAngle{margin, at_deg};
    }
  }
  return out;
}

NaturalFrequencies natural_frequencies(const CamFollowerSystem& sys) {
  const CamFollowerParameters& p = sys.parameters();
  const DerivedProperties& d = sys.derived();
  const double kf = p.follower.stiffness_N_per_m;
  const double kh = d.contact_stiffness_base_N_per_m;
  const double ke = p.spring.stiffness_N_per_m + kf * kh / (kf + kh);
  const double m0 = 0.5 * p.spring.mass_kg;
  return {std::sqrt(p.camshaft.torsional_stiffness_N_m_per_rad / d.total_inertia_kg_m2),
          std::sqrt(ke / p.follower.mass_kg),
          2.0 * std::sqrt(p.spring.stiffness_N_per_m / m0)};
}

}  // namespace coscad
