#include "reference/cam_geometry.h"

#include <cmath>
#include <numbers>

namespace coscad {
namespace {

void keep_min(std::optional<AtAngle>& slot, double value, double angle_deg) {
  if (!slot || value < slot->value) slot = AtAngle{value, angle_deg};
}
void keep_max(std::optional<AtAngle>& slot, double value, double angle_deg) {
  if (!slot || value > slot->value) slot = AtAngle{value, angle_deg};
}

std::string mm(double metres) { return format_number(std::round(metres * 1e7) / 1e4) + " mm"; }
std::string deg(double degrees) { return format_number(std::round(degrees * 100.0) / 100.0) + " deg"; }

}  // namespace

CamGeometryReport analyse_cam_geometry(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                       double step_deg) {
  CamGeometryReport r;
  const double to_deg = 180.0 / std::numbers::pi;
  r.base_circle_pressure_deg = 0.0 - std::asin(g.offset_m / (g.base_radius_m + g.roller_radius_m)) * to_deg;  // +0 at e = 0
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  // The surface point runs clockwise about the axis as theta grows: its
  // polar angle must fall at every step.
  const ProfilePoint start = profile_point(g, 0.0, lift.at(0.0));
  double previous_polar = std::atan2(start.y, start.x);
  for (int k = 0; k < n; ++k) {
    const double angle = k * step_deg;
    const double theta = angle / to_deg;
    const LiftValues l = lift.at(theta);
    if (k > 0 && !r.surface_doubles_back_deg) {
      const ProfilePoint p = profile_point(g, theta, l);
      const double polar = std::atan2(p.y, p.x);
      const double turn = std::remainder(polar - previous_polar, 2.0 * std::numbers::pi);
      if (turn >= 0.0) r.surface_doubles_back_deg = angle;
      previous_polar = polar;
    }
    const SegmentKind kind = program.segments()[program.segment_index(theta)].kind;
    const double phi = pressure_angle(g, l) * to_deg;
    if (kind == SegmentKind::rise) keep_max(r.rise_pressure_max_deg, phi, angle);
    if (kind == SegmentKind::fall) keep_min(r.return_pressure_min_deg, phi, angle);
    const double rho = pitch_curvature_radius(g, l);
    if (!std::isfinite(rho)) continue;
    if (rho > 0.0) {
      keep_min(r.pitch_convex_min_m, rho, angle);
      if (rho > g.roller_radius_m) keep_min(r.surface_convex_min_m, rho - g.roller_radius_m, angle);
      else r.undercut = true;
    } else {
      keep_min(r.surface_concave_min_m, g.roller_radius_m - rho, angle);
    }
  }
  return r;
}

std::string undercut_message(const CamGeometry& g, const CamGeometryReport& r) {
  if (!r.undercut) {
    return "the cam surface doubles back around the cam axis at cam angle " + deg(*r.surface_doubles_back_deg) +
           " (base circle radius " + mm(g.base_radius_m) + ", roller radius " + mm(g.roller_radius_m) +
           "): no cam of this lift can be cut about its axis; use a larger base circle "
           "(cam.base_circle_diameter_m) or a smaller roller (cam.roller_diameter_m)";
  }
  return "the cam profile is undercut: at cam angle " + deg(r.pitch_convex_min_m->cam_angle_deg) +
         " the pitch curve's radius of curvature is " + mm(r.pitch_convex_min_m->value) + ", under the roller radius " +
         mm(g.roller_radius_m) + ", so the roller cannot follow the surface; use a larger base circle "
         "(cam.base_circle_diameter_m) or a smaller roller (cam.roller_diameter_m)";
}

std::vector<std::string> pressure_angle_warnings(const CamGeometryReport& r, double limit_deg) {
  std::vector<std::string> out;
  auto check = [&](const std::optional<AtAngle>& a, const char* stroke) {
    if (a && std::abs(a->value) > limit_deg) {
      out.push_back("the pressure angle on the " + std::string(stroke) + " reaches " + deg(a->value) +
                    " at cam angle " + deg(a->cam_angle_deg) + ", beyond cam.pressure_angle_limit_deg = " +
                    format_number(limit_deg) + " deg (a larger base circle or an offset lowers it)");
    }
  };
  check(r.rise_pressure_max_deg, "rise");
  check(r.return_pressure_min_deg, "return");
  return out;
}

ProfileRow profile_row(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program, double angle_deg) {
  const double theta = angle_deg * std::numbers::pi / 180.0;
  const LiftValues l = lift.at(theta);
  const double y = g.y0_m + l.s;
  const double st = std::sin(theta), ct = std::cos(theta);
  const ProfilePoint surface = profile_point(g, theta, l);
  const double rho = pitch_curvature_radius(g, l);
  return {angle_deg, program.segment_index(theta), y * st + g.offset_m * ct, y * ct - g.offset_m * st,
          surface.x, surface.y, rho, rho - g.roller_radius_m, pressure_angle(g, l) * 180.0 / std::numbers::pi};
}

std::vector<ProfileRow> cam_profile(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                    double step_deg) {
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  std::vector<ProfileRow> rows;
  rows.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) rows.push_back(profile_row(g, lift, program, k * step_deg));
  return rows;
}

}  // namespace coscad
