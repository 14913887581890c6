// The cam as a manufactured part (issue 16): pressure angle per stroke,
// radius of curvature of the pitch curve and of the cam surface, the
// undercut test, and the profile's coordinates for manufacture. Defined in
// docs/model.md section 6.1.
//
// Conventions (docs/geometry.md): the cam turns counter-clockwise at +w in
// the fixed frame, theta the cam angle; the follower moves along a vertical
// line offset by e to the right (+x) of the cam axis, so e > 0 lowers the
// rise's pressure angle. The pressure angle phi, tan(phi) = (ds - e) /
// (y0 + s), is positive on a rise at e = 0. In the cam-fixed frame the
// roller centre (the pitch point) is (A.1)
//   x = (y0 + s) sin(theta) + e cos(theta),  y = (y0 + s) cos(theta) - e sin(theta),
// and runs clockwise as theta grows. The pitch curve's radius of curvature
// rho (kinematics.h) is positive where it is convex; the cam surface lies
// R_r inside it, R_c = rho - R_r: convex where rho > R_r, concave (R_c < 0)
// where rho < 0, and undercut where 0 < rho < R_r (the roller cannot follow:
// the offset curve folds on itself).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/kinematics.h"

namespace coscad {

// A value and the cam angle [deg] where it occurs.
struct AtAngle {
  double value;
  double cam_angle_deg;
};

struct CamGeometryReport {
  std::optional<AtAngle> rise_pressure_max_deg;     // largest signed phi on the rises
  std::optional<AtAngle> return_pressure_min_deg;   // smallest signed phi on the returns
  double base_circle_pressure_deg;                  // phi on the base circle, -asin(e / R0)
  std::optional<AtAngle> pitch_convex_min_m;        // smallest rho > 0
  std::optional<AtAngle> surface_convex_min_m;      // smallest R_c > 0
  std::optional<AtAngle> surface_concave_min_m;     // smallest |R_c| where rho < 0
  bool undercut = false;                            // some 0 < rho < R_r
  // The first cam angle [deg] where the surface's polar angle about the cam
  // axis runs backwards (the cam is not star-shaped about its axis: a radius
  // from the axis meets the surface twice, which the polar mass integrals
  // of A.6 and the profile radius c(theta) of A.7 cannot describe).
  std::optional<double> surface_doubles_back_deg;
  // Work done: lift evaluations of the scan (coarse points, refined grid
  // points and the doubles-back check's extra points).
  std::size_t points_evaluated = 0;
  // The dynamics refuse either (simulate, the studies).
  bool refused() const { return undercut || surface_doubles_back_deg.has_value(); }
};

// The report of a scan every `step_deg` of cam angle (k step_deg, k = 0 ..
// 360 / step_deg - 1); strokes are the program's segments. `lift` is what is
// cut: the program itself or a machined lift.
//
// analyse_cam_geometry finds the exhaustive scan's grid points without
// visiting them all: samples every kGeometryCoarseStepDeg (a machined lift,
// a lift table) or kGeometryCoarseStepLawsDeg (a program of the laws
// alone), then a tenth as densely in the cells that could hold a better
// value than the best sample, then every `step_deg` point of the cells
// still in question, with the exhaustive scan's expressions
// (docs/geometry.md, "How the scan works"). analyse_cam_geometry_exhaustive
// visits every grid point: the reference the tests compare with, field by
// field.
inline constexpr double kGeometryStepDeg = 0.01;
inline constexpr double kGeometryCoarseStepDeg = 0.5;      // a machined lift, a lift table
inline constexpr double kGeometryCoarseStepLawsDeg = 1.0;  // a program of the laws alone
CamGeometryReport analyse_cam_geometry(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                       double step_deg = kGeometryStepDeg);
CamGeometryReport analyse_cam_geometry_exhaustive(const CamGeometry& g, const LiftProfile& lift,
                                                  const CamProgram& program, double step_deg = kGeometryStepDeg);

// A cam the dynamics refuse (CamGeometryReport::refused): the message names
// the cam angle, the pitch radius or base radius, the roller radius and the fix.
class UndercutError : public InputError {
 public:
  using InputError::InputError;
};
std::string undercut_message(const CamGeometry& g, const CamGeometryReport& r);

// Pressure angles over `limit_deg` (cam.pressure_angle_limit_deg): one
// warning per stroke, naming it, the cam angle and the value; empty if none.
std::vector<std::string> pressure_angle_warnings(const CamGeometryReport& r, double limit_deg);

// One row of the profile export (coscad profile): cam-fixed frame [m].
struct ProfileRow {
  double cam_angle_deg;
  std::size_t segment;
  double pitch_x_m, pitch_y_m;
  double surface_x_m, surface_y_m;
  double pitch_radius_m;    // rho, signed; +inf where straight
  double surface_radius_m;  // R_c = rho - R_r
  double pressure_angle_deg;
};
ProfileRow profile_row(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program, double angle_deg);
// Rows every step_deg from 0 (excluded: 360).
std::vector<ProfileRow> cam_profile(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                    double step_deg);

}  // namespace coscad
