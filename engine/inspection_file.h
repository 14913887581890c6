// Measured lift-error tables (thesis 5.3 (a): inspection data at 1 degree
// from a cam inspection machine). CSV: cam angle in degrees, then one or
// more lift-error columns in metres (one per measured cam), any spacing,
// '#' comment lines and one optional header line (the numeric layer of
// engine/csv_file.h). Angles start at 0 and increase; a table that stops
// short of 360 degrees (by at most 10) is closed periodically with its
// 0-degree row.
#pragma once

#include <string>
#include <vector>

#include "engine/csv_file.h"  // the CSV layer: parse_numeric_csv, read_text_file

namespace coscad {

struct InspectionTable {
  std::vector<double> angle_rad;
  std::vector<std::vector<double>> realisations_m;  // one per error column
};

// Throws InputError naming the file, the line, the field, the expected
// range and unit and the value received.
InspectionTable read_inspection_file(const std::string& path);
InspectionTable parse_inspection_text(const std::string& text, const std::string& source);

}  // namespace coscad
