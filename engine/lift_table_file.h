// Lift tables and work-load tables as CSV files (the numeric CSV layer of
// engine/csv_file.h; docs/model.md sections 5.4 and 7.3).
//
// Lift table: a header line naming the columns, `cam_angle_deg` and `lift_m`
// or `lift_mm`, then rows of cam angle (deg, strictly increasing, at most
// kMaxTableGapDeg apart, in [0, 360]) and lift. The rounding of the lifts is
// read off their decimals (three decimals in mm: 1 um). A lift above 1 m
// under a lift_m header is taken for millimetres and refused.
//
// Work-load table: header `cam_angle_deg,work_load_N`, rows of cam angle
// (deg, strictly increasing, in [0, 360)) and the work load (N, positive
// opposing the lift); periodic, linear between rows and across 360 deg.
#pragma once

#include <string>

#include "engine/case.h"
#include "reference/lift_table.h"

namespace coscad {

LiftTable parse_lift_table_text(const std::string& text, const std::string& source);
LiftTable read_lift_table_file(const std::string& path, const std::string& key);

struct WorkLoadTable {
  std::vector<double> angle_deg;
  std::vector<double> load_N;
};
WorkLoadTable parse_work_load_text(const std::string& text, const std::string& source);

}  // namespace coscad
