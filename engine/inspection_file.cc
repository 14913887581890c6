#include "engine/inspection_file.h"

#include <cmath>
#include <numbers>

#include "reference/input_error.h"

namespace coscad {
namespace {

// Largest |error| accepted: 1 cm is far beyond any lift error (the thesis's
// tolerances are 0.0068-0.127 mm); larger values are almost surely mm.
constexpr double kMaxErrorM = 0.01;
constexpr double kMaxWrapGapDeg = 10.0;

}  // namespace

InspectionTable parse_inspection_text(const std::string& text, const std::string& source) {
  InspectionTable t;
  const CsvNumbers csv = parse_numeric_csv(
      text, source, [](std::size_t i) { return i == 0 ? "a cam angle in deg" : "a lift error in m"; },
      "cam angle (deg) and at least one lift error (m), comma-separated");
  std::vector<double> degrees;
  for (const CsvLine& row : csv.lines) {
    const std::string at = source + ":" + std::to_string(row.line);
    const std::vector<double>& values = row.values;
    const std::size_t columns = values.size();
    for (std::size_t i = 1; i < columns; ++i) {
      if (std::abs(values[i]) > kMaxErrorM) {
        throw_input_error(at + ": field " + std::to_string(i + 1),
                          "a lift error in m with |e| <= " + format_number(kMaxErrorM) + " m (millimetres given?)",
                          format_number(values[i]));
      }
    }
    const double angle = values[0];
    if (degrees.empty() && angle != 0.0) {
      throw_input_error(at + ": field 1", "the first cam angle 0 deg (the table covers 0-360 deg)", format_number(angle));
    }
    if (!degrees.empty() && !(angle > degrees.back())) {
      throw_input_error(at + ": field 1",
                        "a cam angle above " + format_number(degrees.back()) + " deg (angles increasing)",
                        format_number(angle));
    }
    if (angle > 360.0) throw_input_error(at + ": field 1", "a cam angle in [0, 360] deg", format_number(angle));
    degrees.push_back(angle);
    if (t.realisations_m.empty()) t.realisations_m.resize(columns - 1);
    for (std::size_t i = 1; i < columns; ++i) t.realisations_m[i - 1].push_back(values[i]);
  }
  if (degrees.size() < 4) {
    throw_input_error(source, "at least 4 data lines covering 0-360 deg", std::to_string(degrees.size()));
  }
  if (360.0 - degrees.back() > kMaxWrapGapDeg) {
    throw_input_error(source, "a last cam angle within " + format_number(kMaxWrapGapDeg) +
                                  " deg of 360 (the table covers 0-360 deg)",
                      format_number(degrees.back()));
  }
  if (degrees.back() < 360.0) {  // close the period with the 0-degree row
    degrees.push_back(360.0);
    for (auto& r : t.realisations_m) r.push_back(r.front());
  }
  for (double d : degrees) t.angle_rad.push_back(d == 360.0 ? 2.0 * std::numbers::pi : d * std::numbers::pi / 180.0);
  return t;
}

InspectionTable read_inspection_file(const std::string& path) {
  return parse_inspection_text(read_text_file(path, "lift_error.file"), path);
}

}  // namespace coscad
