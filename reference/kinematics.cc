#include "reference/kinematics.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "reference/input_error.h"

namespace coscad {

CamGeometry make_cam_geometry(const CamParameters& cam) {
  const double rb = 0.5 * cam.base_circle_diameter_m;
  const double rr = 0.5 * cam.roller_diameter_m;
  const double r0 = rb + rr;
  if (!(std::abs(cam.offset_m) < r0)) {
    throw_input_error("cam.offset_m",
                      "|e| < R_b + R_r = " + format_readable(r0) + " m", format_number(cam.offset_m));
  }
  return {rb, rr, cam.offset_m, std::sqrt(r0 * r0 - cam.offset_m * cam.offset_m)};
}

double pressure_angle(const CamGeometry& g, const LiftValues& l) {
  return std::atan2(l.ds - g.offset_m, g.y0_m + l.s);
}

ProfilePoint profile_point(const CamGeometry& g, double theta, const LiftValues& l) {
  // Pitch point (A.1) and the roller offset along the outward normal of the
  // pitch curve; the normal makes the pressure angle with the follower line.
  const double y = g.y0_m + l.s;
  const double st = std::sin(theta), ct = std::cos(theta);
  const double xp = y * st + g.offset_m * ct;
  const double yp = y * ct - g.offset_m * st;
  // Tangent dP/dtheta = (ds - e) * (sin, cos) + y * (cos, -sin).
  const double p = l.ds - g.offset_m;
  const double tx = p * st + y * ct;
  const double ty = p * ct - y * st;
  const double norm = std::hypot(tx, ty);
  // The pitch point runs clockwise as theta grows, so the outward normal is
  // the tangent turned by +90 degrees; the roller centre is the pitch point,
  // the profile lies R_r inside it.
  const double nx = -ty / norm;
  const double ny = tx / norm;
  return {xp - g.roller_radius_m * nx, yp - g.roller_radius_m * ny};
}

double profile_radius(const CamGeometry& g, const LiftValues& l) {
  const double y = g.y0_m + l.s;
  const double p = l.ds - g.offset_m;
  const double pitch_dot_normal = (y * y - g.offset_m * p) / std::hypot(y, p);
  const double c2 = y * y + g.offset_m * g.offset_m + g.roller_radius_m * g.roller_radius_m -
                    2.0 * g.roller_radius_m * pitch_dot_normal;
  return std::sqrt(c2);
}

CamMassProperties cam_mass_properties(const CamParameters& cam, const LiftProfile& lift,
                                      double step_deg) {
  const CamGeometry g = make_cam_geometry(cam);
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  const double h = 2.0 * std::numbers::pi / n;
  double m = 0.0, i = 0.0;
  for (int k = 0; k < n; ++k) {  // periodic trapezoid: every node weight h
    const double c = profile_radius(g, lift.at(k * h));
    const double c2 = c * c;
    m += 0.5 * c2;
    i += 0.25 * c2 * c2;
  }
  const double rho_l = cam.density_kg_per_m3 * cam.thickness_m;
  return {rho_l * m * h, rho_l * i * h};
}

}  // namespace coscad
