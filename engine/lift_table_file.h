// Lift tables and work-load tables as CSV files (the named-column layer of
// engine/csv_file.h; docs/model.md sections 5.4 and 7.3). Both start with a
// header line naming their columns; further columns are ignored when named.
//
// Lift table: columns `cam_angle_deg` and `lift_m` or `lift_mm`, rows of
// cam angle (deg, strictly increasing, at most kMaxTableGapDeg apart, in
// [0, 360]) and lift. The rounding of the lifts is read off their decimals
// (three decimals in mm: 1 um). A lift above 1 m under lift_m is taken for
// millimetres, and lifts all below 0.1 mm under lift_mm for metres; both
// are refused.
//
// Whole-cam table (program.table_file): angles up to 2 pi are taken for
// radians and refused; program.table_start_deg turns the table (its angle
// a is at cam angle a + start, modulo 360); the lift at cam angle 0 must be
// on the base circle.
//
// Work-load table: columns `cam_angle_deg,work_load_N`, rows of cam angle
// (deg, strictly increasing, in [0, 360), or a last 360 row repeating the 0
// row) and the work load (N, positive opposing the lift); periodic, linear
// between rows and across 360 deg.
#pragma once

#include <optional>
#include <string>

#include "engine/case.h"
#include "reference/lift_table.h"

namespace coscad {

LiftTable parse_lift_table_text(const std::string& text, const std::string& source);
LiftTable read_lift_table_file(const std::string& path, const std::string& key);

// The table turned by start_deg in [0, 360): its angle a is at cam angle
// a + start_deg, those past 360 wrapped to the front; a 360 row (the 0 row
// again) is dropped. The table must cover one turn from 0 deg and close
// (within two roundings, `rounding_m` or its decimals'), and a row must
// land on cam angle 0. Throws InputError naming the row, or
// program.table_start_deg.
LiftTable turn_lift_table(const LiftTable& t, double start_deg, std::optional<double> rounding_m);

// The case's whole-cam table (Case::files.program_table), read, checked for
// degrees, turned by program.table_start_deg and checked to start on the
// base circle.
LiftTable read_program_table(const Case& c);

struct WorkLoadTable {
  std::vector<double> angle_deg;
  std::vector<double> load_N;
};
WorkLoadTable parse_work_load_text(const std::string& text, const std::string& source);

}  // namespace coscad
