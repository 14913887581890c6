#include "reports/profile_writer.h"

#include <algorithm>
#include <cmath>

#include "engine/case_keys.h"
#include "engine/resources.h"
#include "reference/input_error.h"
#include "reports/printf_string.h"

namespace coscad {
std::string profile_csv(const std::vector<ProfileRow>& rows, const CamProgram& program, const CamGeometry& g,
                        std::optional<LiftErrorMode> machined) {
  std::string csv = std::string("# Cam profile written by coscad profile ") + version() + "\n";
  csv += std::string("# ") + (machined ? "machined lift (lift_error.mode " + to_string(*machined) + ")" : "ideal program") +
         "; cam-fixed frame, origin on the cam axis, metres; the cam turns counter-clockwise (the pitch point runs "
         "clockwise in this frame as the cam angle grows); follower offset e = " + format_number(g.offset_m) +
         " m to +x; radii of curvature signed, positive convex\n";
  csv += "cam_angle_deg,segment,pitch_x_m,pitch_y_m,surface_x_m,surface_y_m,pitch_radius_of_curvature_m,"
         "surface_radius_of_curvature_m,pressure_angle_deg\n";
  for (const ProfileRow& r : rows) {
    csv += format_number(std::round(r.cam_angle_deg * 1e9) / 1e9) + "," +
           segment_kind_name(program.segments()[r.segment].kind) + "," + format_number(r.pitch_x_m) + "," +
           format_number(r.pitch_y_m) + "," + format_number(r.surface_x_m) + "," + format_number(r.surface_y_m) + "," +
           format_number(r.pitch_radius_m) + "," + format_number(r.surface_radius_m) + "," +
           format_number(r.pressure_angle_deg) + "\n";
  }
  return csv;
}

// The SVG's y axis points down, hence the minus signs.
std::string profile_svg(const std::vector<ProfileRow>& rows, const CamGeometry& g, const ProfileRow& at) {
  double extent = g.base_radius_m + 2.0 * g.roller_radius_m;
  for (const ProfileRow& r : rows) extent = std::max({extent, std::hypot(r.pitch_x_m, r.pitch_y_m) + g.roller_radius_m});
  const double half = extent * 1e3 * 1.05;
  auto points = [&](bool pitch) {
    std::string p;
    for (const ProfileRow& r : rows) {
      const double x = (pitch ? r.pitch_x_m : r.surface_x_m) * 1e3, y = -(pitch ? r.pitch_y_m : r.surface_y_m) * 1e3;
      p += printf_string("%.4f,%.4f ", x, y);
    }
    return p;
  };
  std::string out = printf_string(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"%.3f %.3f %.3f %.3f\" width=\"600\" "
      "height=\"600\">\n<title>cam profile (mm, cam-fixed frame; the cam turns counter-clockwise)</title>\n",
      -half, -half, 2.0 * half, 2.0 * half);
  const double stroke = half / 300.0;
  out += printf_string("<polygon points=\"%s\" fill=\"#d8dde6\" stroke=\"#1f3b73\" stroke-width=\"%.4f\"/>\n",
                       points(false).c_str(), 2 * stroke);
  out += printf_string("<circle cx=\"0\" cy=\"0\" r=\"%.4f\" fill=\"none\" stroke=\"#777\" stroke-width=\"%.4f\" "
                       "stroke-dasharray=\"%.4f\"/>\n",
                       g.base_radius_m * 1e3, stroke, 4 * stroke);
  out += printf_string("<polygon points=\"%s\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"%.4f\" "
                       "stroke-dasharray=\"%.4f\"/>\n",
                       points(true).c_str(), stroke, 6 * stroke);
  out += printf_string("<circle cx=\"%.4f\" cy=\"%.4f\" r=\"%.4f\" fill=\"none\" stroke=\"#117a65\" "
                       "stroke-width=\"%.4f\"/>\n",
                       at.pitch_x_m * 1e3, -at.pitch_y_m * 1e3, g.roller_radius_m * 1e3, 2 * stroke);
  out += printf_string("<circle cx=\"0\" cy=\"0\" r=\"%.4f\" fill=\"#000\"/>\n", 3 * stroke);
  out += printf_string("<text x=\"%.3f\" y=\"%.3f\" font-size=\"%.3f\">roller at cam angle %s deg; "
                       "outline: cam surface, dashed: base circle and pitch curve</text>\n",
                       -half * 0.97, -half * 0.92, half / 25.0, format_number(at.cam_angle_deg).c_str());
  return out + "</svg>\n";
}

}  // namespace coscad
