// The pieces of the equations that the full model (cam_follower_system.h)
// and the reduced models (reduced_follower_system.h) share, as small inline
// functions so that every model evaluates them with the same operations:
// the unilateral Hertz contact (docs/model.md section 7.1), the guide
// friction with its stick band (7.2), the restart event at the lift's and
// the work load's steps (11.2) and the static start (8).
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "reference/contact.h"
#include "reference/kinematics.h"
#include "reference/lift.h"

namespace coscad {

// The contact at one cam angle: the lift there, its pressure angle and
// curvature, K_h and the unclamped vertical force.
struct ContactState {
  LiftValues lift;
  double tan_phi;
  // cos^2(phi) = y_sq / r2 and K_h = 1 / compliance, taken only where a
  // sample reads them (two divisions off every right-hand side).
  double y_sq;                // (y0 + s)^2
  double r2;                  // (y0 + s)^2 + (ds - e)^2
  double compliance_m_per_N;  // 1 / K_h
  double unclamped_force_N;   // g0 = K_h cos^2(phi) (s + y_cam - y_roller) + F_p
  double cos2_phi() const { return y_sq / r2; }
  double stiffness_N_per_m() const { return 1.0 / compliance_m_per_N; }
};

// The contact of the lift values `lift` with the cam side at y_cam (the
// camshaft's y1; 0 for a rigid camshaft) and the roller at y_roller (4.4,
// 4.8-4.11): g0 = K_h cos^2(phi) (s + y_cam - y_roller) + F_p, with one
// division after the logarithm of K_h (the chain every stage waits on).
inline ContactState contact_state(const CamGeometry& geometry, const ContactStiffness& stiffness,
                                  const LiftValues& lift, double y_cam, double y_roller, double preload_N) {
  ContactState c;
  c.lift = lift;
  const PitchPoint pp = pitch_point(geometry, c.lift);
  c.tan_phi = pp.p / pp.y;
  const double y_sq = pp.y * pp.y;
  c.y_sq = y_sq;
  c.r2 = pp.r2;
  const double compliance = stiffness.compliance_at_pitch_radius(pp.radius);
  c.compliance_m_per_N = compliance;
  c.unclamped_force_N = y_sq * (c.lift.s + y_cam - y_roller) / (pp.r2 * compliance) + preload_N;
  return c;
}

// The guide friction's stick band (docs/model.md section 7.2, R36): for
// |v| <= kStickVelocity the friction is the force that holds the
// follower, bounded by the Coulomb force, plus the force that brings the
// velocity left in the band to zero over kStickRelaxation.
inline constexpr double kStickVelocity_m_per_s = 1e-9;
inline constexpr double kStickRelaxation_s = 1e-3;

struct GuideFriction {
  double force_N;  // F_cb, signed (positive opposes upward motion)
  int mode;        // +1: F_cb = +F_max, -1: -F_max, 0: the holding force
};

// The friction on the valve-side mass `mass_kg` moving at v under the
// force `free` it feels without friction, with Coulomb bound friction_max
// (= mu_g F_v |tan phi|): opposing v outside the stick band; inside it the
// holding force free + m v / tau as far as F_max allows, beyond which the
// follower breaks away at F_max. `frozen_mode`: that branch whatever v.
inline GuideFriction guide_friction(double free, double friction_max, double v, double mass_kg,
                                    const int* frozen_mode) {
  int mode;
  double hold = 0.0;
  if (frozen_mode) {
    mode = *frozen_mode;
    if (mode == 0) hold = free + mass_kg * v * (1.0 / kStickRelaxation_s);
  } else if (v > kStickVelocity_m_per_s) {
    mode = 1;
  } else if (v < -kStickVelocity_m_per_s) {
    mode = -1;
  } else {
    hold = free + mass_kg * v * (1.0 / kStickRelaxation_s);
    mode = hold > friction_max ? 1 : (hold < -friction_max ? -1 : 0);
  }
  return {mode == 0 ? hold : (mode > 0 ? friction_max : -friction_max), mode};
}

// The friction event g1 (docs/model.md section 11.2): zero at v = 0 and at
// the edges of the stick band, weighted by mu_g |tan phi| so that there is
// no event where there is no friction.
inline double friction_event_value(double v, double friction_factor, double tan_phi) {
  return v * (std::abs(v) - kStickVelocity_m_per_s) * (friction_factor * std::abs(tan_phi));
}

// The restart event g2 = sin(pi m(theta)) over the sorted breaks (not
// empty): m counts breaks continuously over unwrapped cam angle, cycle * n
// + i + the fraction of the way from break i to break i + 1.
inline double break_event_value(const std::vector<double>& breaks, double theta) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const std::size_t n = breaks.size();
  double cycle = std::floor((theta - breaks[0]) / two_pi);
  const double w = theta - cycle * two_pi;  // in [b_0, b_0 + 2 pi)
  std::size_t i = 0;
  while (i + 1 < n && w >= breaks[i + 1]) ++i;
  const double next = i + 1 < n ? breaks[i + 1] : breaks[0] + two_pi;
  const double m = cycle * static_cast<double>(n) + static_cast<double>(i) + (w - breaks[i]) / (next - breaks[i]);
  return std::sin(std::numbers::pi * m);
}

// The static start (docs/model.md section 8): the chain camshaft (K_vs),
// contact (k_contact = K_h cos^2 phi), follower (K_f) in series, K_eq,
// shares the load plus the spring's K_rs s0 with the return spring, so the
// contact carries dF = (F_w + K_rs s0) K_eq / (K_eq + K_rs) more; an
// infinite stiffness is a rigid link (1/inf = 0 exactly).
struct StaticPositions {
  double y1, y2, y3;  // camshaft, roller, follower
};
inline StaticPositions static_follower_positions(double k_vs, double k_contact, double k_f, double k_rs,
                                                 double load_N, double s0) {
  const double k_eq = 1.0 / (1.0 / k_vs + 1.0 / k_contact + 1.0 / k_f);
  const double df = (load_N + k_rs * s0) * k_eq / (k_eq + k_rs);
  StaticPositions p;
  p.y1 = -df / k_vs;
  p.y2 = p.y1 + s0 - df / k_contact;
  p.y3 = p.y2 - df / k_f;
  return p;
}

}  // namespace coscad
