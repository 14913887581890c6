#include "engine/lift_table_file.h"

#include <algorithm>
#include <cmath>

#include "engine/csv_file.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

// Largest lift read under a lift_m header: program.lift_m's own bound.
constexpr double kMaxLiftM = 1.0;

// The quantum of a written number: 10^(exponent - decimals), "9.000" 1e-3,
// "1.5e-3" 1e-4, "12" 1.
double written_quantum(const std::string& field) {
  int exponent = 0;
  std::string mantissa = field;
  const auto e = field.find_first_of("eE");
  if (e != std::string::npos) {
    exponent = std::atoi(field.c_str() + e + 1);
    mantissa = field.substr(0, e);
  }
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

std::string header_text(const CsvNumbers& csv) {
  std::string h;
  for (const std::string& name : csv.header) h += (h.empty() ? "" : ",") + name;
  return "'" + h + "'";
}

// Angles strictly increasing within [0, 360] (deg) and, when max_gap > 0,
// at most max_gap apart.
void check_angles(const CsvNumbers& csv, const std::string& source, double max_gap) {
  for (std::size_t i = 0; i < csv.lines.size(); ++i) {
    const CsvLine& row = csv.lines[i];
    const std::string at = source + ":" + std::to_string(row.line) + ": field 1";
    const double angle = row.values[0];
    if (angle < 0.0 || angle > 360.0) throw_input_error(at, "a cam angle in [0, 360] deg", format_number(angle));
    if (i == 0) continue;
    const double previous = csv.lines[i - 1].values[0];
    if (angle == previous) {
      throw_input_error(at, "a cam angle above " + format_number(previous) + " deg (a duplicate of line " +
                                std::to_string(csv.lines[i - 1].line) + ")",
                        format_number(angle));
    }
    if (!(angle > previous)) {
      throw_input_error(at, "a cam angle above " + format_number(previous) + " deg (angles increasing)",
                        format_number(angle));
    }
    if (max_gap > 0.0 && angle - previous > max_gap) {
      throw_input_error(at, "a cam angle within " + format_number(max_gap) + " deg of the previous row's " +
                                format_number(previous) + " deg",
                        format_number(angle));
    }
  }
}

}  // namespace

LiftTable parse_lift_table_text(const std::string& text, const std::string& source) {
  const CsvNumbers csv = parse_numeric_csv(
      text, source, [](std::size_t i) { return i == 0 ? "a cam angle in deg" : "a lift"; },
      "cam angle (deg) and lift, comma-separated");
  const bool named = csv.header.size() == 2 && csv.header[0] == "cam_angle_deg" &&
                     (csv.header[1] == "lift_m" || csv.header[1] == "lift_mm");
  if (!named) {
    throw_input_error(source + ":" + std::to_string(csv.header_line == 0 ? 1 : csv.header_line),
                      "a header line 'cam_angle_deg,lift_m' or 'cam_angle_deg,lift_mm'",
                      csv.header.empty() ? "no header" : header_text(csv));
  }
  const bool mm = csv.header[1] == "lift_mm";
  if (!csv.lines.empty() && csv.lines.front().values.size() != 2) {
    throw_input_error(source + ":" + std::to_string(csv.lines.front().line), "2 fields (cam angle, lift)",
                      std::to_string(csv.lines.front().values.size()));
  }
  check_angles(csv, source, kMaxTableGapDeg);
  LiftTable t;
  t.source = source;
  double quantum = 0.0;
  for (const CsvLine& row : csv.lines) {
    const double lift = row.values[1] * (mm ? 1e-3 : 1.0);
    if (!mm && std::abs(lift) > kMaxLiftM) {
      throw_input_error(source + ":" + std::to_string(row.line) + ": field 2",
                        "a lift in m up to " + format_number(kMaxLiftM) + " (the header says lift_m; millimetres given?)",
                        format_number(row.values[1]));
    }
    const double q = written_quantum(row.fields[1]) * (mm ? 1e-3 : 1.0);
    quantum = quantum == 0.0 ? q : std::min(quantum, q);
    t.angle_deg.push_back(row.values[0]);
    t.lift_m.push_back(lift);
    t.line.push_back(row.line);
  }
  t.detected_rounding_m = quantum;
  return t;
}

LiftTable read_lift_table_file(const std::string& path, const std::string& key) {
  return parse_lift_table_text(read_text_file(path, key), path);
}

WorkLoadTable parse_work_load_text(const std::string& text, const std::string& source) {
  const CsvNumbers csv = parse_numeric_csv(
      text, source, [](std::size_t i) { return i == 0 ? "a cam angle in deg" : "a work load in N"; },
      "cam angle (deg) and work load (N), comma-separated");
  if (!(csv.header.size() == 2 && csv.header[0] == "cam_angle_deg" && csv.header[1] == "work_load_N")) {
    throw_input_error(source + ":" + std::to_string(csv.header_line == 0 ? 1 : csv.header_line),
                      "a header line 'cam_angle_deg,work_load_N'",
                      csv.header.empty() ? "no header" : header_text(csv));
  }
  if (csv.lines.size() < 2 || csv.lines.front().values.size() != 2) {
    throw_input_error(source, "at least 2 rows of 2 fields (cam angle in deg, work load in N)",
                      std::to_string(csv.lines.size()) + " rows");
  }
  check_angles(csv, source, 0.0);
  WorkLoadTable t;
  for (const CsvLine& row : csv.lines) {
    if (row.values[0] >= 360.0) {
      throw_input_error(source + ":" + std::to_string(row.line) + ": field 1",
                        "a cam angle in [0, 360) deg (the table repeats every turn)", format_number(row.values[0]));
    }
    t.angle_deg.push_back(row.values[0]);
    t.load_N.push_back(row.values[1]);
  }
  return t;
}

}  // namespace coscad
