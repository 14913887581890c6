#include "engine/inspection_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "reference/input_error.h"

namespace coscad {
namespace {

// Largest |error| accepted: 1 cm is far beyond any lift error (the thesis's
// tolerances are 0.0068-0.127 mm); larger values are almost surely mm.
constexpr double kMaxErrorM = 0.01;
constexpr double kMaxWrapGapDeg = 10.0;

std::optional<double> number(const std::string& field) {
  const auto b = field.find_first_not_of(" \t\r");
  if (b == std::string::npos) return std::nullopt;
  const auto e = field.find_last_not_of(" \t\r");
  const std::string s = field.substr(b, e - b + 1);
  double x = 0.0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

std::string trimmed(const std::string& field) {
  const auto b = field.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = field.find_last_not_of(" \t\r");
  return field.substr(b, e - b + 1);
}

}  // namespace

CsvNumbers parse_numeric_csv(const std::string& text, const std::string& source,
                             const std::function<std::string(std::size_t)>& field_what,
                             const std::string& fields_expected) {
  CsvNumbers t;
  std::istringstream in(text);
  std::string line;
  int number_of_line = 0;
  bool header_allowed = true;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string at = source + ":" + std::to_string(number_of_line);
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    if (header_allowed && !number(fields.empty() ? "" : fields[0])) {
      header_allowed = false;  // one header line of names
      for (const std::string& name : fields) t.header.push_back(trimmed(name));
      t.header_line = number_of_line;
      continue;
    }
    header_allowed = false;
    if (fields.size() < 2) throw_input_error(at, fields_expected, std::to_string(fields.size()) + " field");
    if (columns == 0) columns = fields.size();
    if (fields.size() != columns) {
      throw_input_error(at, std::to_string(columns) + " fields like the first data line",
                        std::to_string(fields.size()));
    }
    CsvLine row;
    row.line = number_of_line;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto x = number(fields[i]);
      const std::string what = field_what(i);
      if (!x) throw_input_error(at + ": field " + std::to_string(i + 1), what + " (a number)", "'" + fields[i] + "'");
      if (!std::isfinite(*x)) throw_input_error(at + ": field " + std::to_string(i + 1), what + " (finite)", format_number(*x));
      row.values.push_back(*x);
      row.fields.push_back(trimmed(fields[i]));
    }
    t.lines.push_back(std::move(row));
  }
  return t;
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(what + " '" + path + "'", "a readable CSV file", "no such readable file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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
