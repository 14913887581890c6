// Kinematics and geometry of a disk cam with a translating, offset roller
// follower (thesis 4.10, A.1-A.7): docs/model.md sections 4.4 (mass and
// inertia, A.7 corrected, R11) and 6 (pressure angle, curvature, R3).
//
// R0 = R_b + R_r, y0 = sqrt(R0^2 - e^2) (A.2), y = y0 + s the distance of the
// roller centre from the cam axis along the follower line.
#pragma once

#include <cmath>
#include <limits>

#include "reference/lift.h"
#include "reference/parameters.h"

namespace coscad {

struct CamGeometry {
  double base_radius_m;    // R_b
  double roller_radius_m;  // R_r
  double offset_m;         // e
  double y0_m;             // sqrt((R_b + R_r)^2 - e^2)
};

// Throws InputError unless R_b > 0, R_r > 0, |e| < R_b + R_r.
CamGeometry make_cam_geometry(const CamParameters& cam);

// Pressure angle phi [rad]: tan(phi) = (ds - e) / (y0 + s).
double pressure_angle(const CamGeometry& g, const LiftValues& lift);

// Radius of curvature of the pitch curve [m], signed: positive where the
// pitch curve is convex; +infinity where it is straight. (4.10) without its
// "- R_r" term, with R0 + y read as y0 + s.
double pitch_curvature_radius(const CamGeometry& g, const LiftValues& lift);

// Radius of curvature of the cam profile R_c = rho_pitch - R_r (4.10) [m];
// negative where the profile is concave.
double profile_curvature_radius(const CamGeometry& g, const LiftValues& lift);

// Point of the cam profile in the cam-fixed frame (A.3-A.5) [m].
struct ProfilePoint {
  double x;
  double y;
};
ProfilePoint profile_point(const CamGeometry& g, double theta_rad, const LiftValues& lift);

// Radial distance c of the profile point (A.7, sign slip corrected so that
// c = R_b on a dwell; general offset form).
double profile_radius(const CamGeometry& g, const LiftValues& lift);

// Cam mass and rotational inertia by the polar formulas (A.6),
// M = rho l Int c^2/2 dtheta, I = rho l Int c^4/4 dtheta, integrated with
// the composite trapezoidal rule at `step_deg` (0.1 deg: the periodic
// trapezoid is within 1e-7 of the converged value for the thesis cams).
struct CamMassProperties {
  double mass_kg;
  double inertia_kg_m2;
};
CamMassProperties cam_mass_properties(const CamParameters& cam, const LiftProfile& lift,
                                      double step_deg = 0.1);

// The roller centre's point in the follower's frame and the pitch curve's
// curvature radius there, which every right-hand side needs: inline.
struct PitchPoint {
  double y;       // y0 + s
  double p;       // ds - e: tan(phi) = p / y
  double r2;      // y^2 + p^2: cos^2(phi) = y^2 / r2
  double radius;  // pitch_curvature_radius
};
inline PitchPoint pitch_point(const CamGeometry& g, const LiftValues& l) {
  PitchPoint pp;
  pp.y = g.y0_m + l.s;
  pp.p = l.ds - g.offset_m;
  pp.r2 = pp.y * pp.y + pp.p * pp.p;
  const double numerator = pp.r2 * std::sqrt(pp.r2);  // (y^2 + p^2)^(3/2), without pow
  const double denominator = pp.y * pp.y + pp.p * (2.0 * l.ds - g.offset_m) - pp.y * l.d2s;
  pp.radius = denominator == 0.0 ? std::numeric_limits<double>::infinity() : numerator / denominator;
  return pp;
}

inline double pitch_curvature_radius(const CamGeometry& g, const LiftValues& l) {
  return pitch_point(g, l).radius;
}

inline double profile_curvature_radius(const CamGeometry& g, const LiftValues& l) {
  return pitch_curvature_radius(g, l) - g.roller_radius_m;
}

}  // namespace coscad
