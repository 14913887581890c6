// Measured lift-error tables (thesis 5.3 (a): inspection data at 1 degree
// from a cam inspection machine). CSV: cam angle in degrees, then one or
// more lift-error columns in metres (one per measured cam), any spacing,
// '#' comment lines and one optional header line. Angles start at 0 and
// increase; a table that stops short of 360 degrees (by at most 10) is
// closed periodically with its 0-degree row.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace coscad {

// The CSV layer shared by the project's tables (inspection errors, lift
// tables, work loads): '#' comment lines and blank lines skipped, one
// optional header line of names (a first line whose first field is not a
// number), then lines of comma-separated finite numbers, all with as many
// fields as the first. Messages name the file and the line:
// `field_what(i)` says what field i (0-based) holds, `fields_expected` what a
// line holds ("cam angle (deg) and at least one lift error (m), comma-separated").
struct CsvLine {
  int line = 0;
  std::vector<double> values;
  std::vector<std::string> fields;  // the text of each field, trimmed
};
struct CsvNumbers {
  std::vector<std::string> header;  // trimmed names; empty without a header line
  int header_line = 0;
  std::vector<CsvLine> lines;
};
CsvNumbers parse_numeric_csv(const std::string& text, const std::string& source,
                             const std::function<std::string(std::size_t)>& field_what,
                             const std::string& fields_expected);

// The whole file; throws InputError "<what> '<path>': expected a readable
// CSV file, got no such readable file".
std::string read_text_file(const std::string& path, const std::string& what);

struct InspectionTable {
  std::vector<double> angle_rad;
  std::vector<std::vector<double>> realisations_m;  // one per error column
};

// Throws InputError naming the file, the line, the field, the expected
// range and unit and the value received.
InspectionTable read_inspection_file(const std::string& path);
InspectionTable parse_inspection_text(const std::string& text, const std::string& source);

}  // namespace coscad
