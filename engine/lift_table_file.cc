#include "engine/lift_table_file.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/csv_file.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

// Largest lift read under a lift_m header: program.lift_m's own bound.
constexpr double kMaxLiftM = 1.0;
// Under a lift_mm header, a table whose largest lift is below this many
// millimetres is taken for metres (0.0254 for the thesis's 25.4 mm) and
// refused: a cam lifting less than 0.1 mm is no cam a designer tabulates,
// and a genuinely smaller lift can be written under lift_m.
constexpr double kMinLiftMm = 0.1;
// Angles this close are one angle (the agreement of typed angles; the
// whole-cam fit uses the same, reference/lift_table.cc).
constexpr double kAngleMatchDeg = 1e-6;
// A whole-cam table whose last angle lies where a turn in radians ends
// (within kMaxTableGapDeg of 2 pi, doubled for the rounding of the written
// radians, or at 2 pi up to a rounding) is taken for radians under its
// cam_angle_deg header; in degrees it would be refused as short of 360.
constexpr double kTurnRad = 2.0 * std::numbers::pi;
constexpr double kRadiansLastMin = kTurnRad - 2.0 * kMaxTableGapDeg * std::numbers::pi / 180.0;
constexpr double kRadiansLastMax = kTurnRad * (1.0 + 1e-3);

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

std::string at_row(const std::string& source, int line, int field) {
  return source + ":" + std::to_string(line) + ": field " + std::to_string(field);
}

// Angles strictly increasing within [0, 360] (deg) and, when max_gap > 0,
// at most max_gap apart.
void check_angles(const std::vector<CsvLine>& lines, const std::string& source, double max_gap) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const CsvLine& row = lines[i];
    const std::string at = at_row(source, row.line, 1);
    const double angle = row.values[0];
    if (angle < 0.0 || angle > 360.0) throw_input_error(at, "a cam angle in [0, 360] deg", format_number(angle));
    if (i == 0) continue;
    const double previous = lines[i - 1].values[0];
    if (angle == previous) {
      throw_input_error(at, "a cam angle above " + format_number(previous) + " deg (a duplicate of line " +
                                std::to_string(lines[i - 1].line) + ")",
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

// Millimetres under lift_m (above 1 m) and metres under lift_mm (every
// lift below kMinLiftMm) are refused with the values that give them away.
void check_lift_unit(const std::vector<CsvLine>& lines, const std::string& source, bool mm) {
  std::size_t largest = 0;
  double lo = 0.0, hi = 0.0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double v = lines[i].values[1];
    if (!mm && std::abs(v) > kMaxLiftM) {
      throw_input_error(at_row(source, lines[i].line, 2),
                        "a lift in m up to " + format_number(kMaxLiftM) + " (the header says lift_m; millimetres given?)",
                        format_number(v));
    }
    if (std::abs(v) > std::abs(lines[largest].values[1])) largest = i;
    lo = i == 0 ? v : std::min(lo, v);
    hi = i == 0 ? v : std::max(hi, v);
  }
  if (!mm || lines.empty()) return;
  const double top = std::abs(lines[largest].values[1]);
  if (top > 0.0 && top < kMinLiftMm) {
    throw_input_error(at_row(source, lines[largest].line, 2),
                      "lifts in mm under the header lift_mm, the largest at least " + format_number(kMinLiftMm) + " mm",
                      "lift values " + format_readable(lo) + " to " + format_readable(hi) +
                          " under lift_mm: these look like metres (write the header lift_m, or the lifts in mm)");
  }
}

}  // namespace

LiftTable parse_lift_table_text(const std::string& text, const std::string& source) {
  const CsvColumns csv = parse_named_columns(
      text, source, {{"cam_angle_deg"}, {"lift_m", "lift_mm"}},
      "a header line 'cam_angle_deg,lift_m' or 'cam_angle_deg,lift_mm'",
      [](std::size_t i) { return i == 0 ? "a cam angle in deg" : "a lift"; });
  const bool mm = csv.names[1] == "lift_mm";
  check_angles(csv.lines, source, kMaxTableGapDeg);
  check_lift_unit(csv.lines, source, mm);
  LiftTable t;
  t.source = source;
  double quantum = 0.0;
  for (const CsvLine& row : csv.lines) {
    const double q = written_quantum(row.fields[1]) * (mm ? 1e-3 : 1.0);
    quantum = quantum == 0.0 ? q : std::min(quantum, q);
    t.angle_deg.push_back(row.values[0]);
    t.lift_m.push_back(row.values[1] * (mm ? 1e-3 : 1.0));
    t.line.push_back(row.line);
  }
  t.detected_rounding_m = quantum;
  return t;
}

LiftTable read_lift_table_file(const std::string& path, const std::string& key) {
  return parse_lift_table_text(read_text_file(path, key), path);
}

LiftTable turn_lift_table(const LiftTable& t, double start_deg, std::optional<double> rounding_m) {
  if (start_deg == 0.0 || t.angle_deg.size() < 2) return t;
  const std::size_t rows = t.angle_deg.size();
  const std::size_t last = rows - 1;
  auto row = [&t](std::size_t i, int field) { return at_row(t.source, t.line[i], field); };
  // The table covers one turn from 0 deg and closes, as an unturned
  // whole-cam table must (docs/model.md section 5.4; reference/lift_table.cc
  // checks the same of the table it fits). Turning moves this table's wrap
  // inside the cam, where the fit would no longer see a step across it, so
  // the closure is checked here, before the turn.
  if (std::abs(t.angle_deg.front()) > kAngleMatchDeg) {
    throw_input_error(row(0, 1), "the first cam angle 0 deg (program.table_start_deg turns a table of one turn from 0 deg)",
                      format_number(t.angle_deg.front()));
  }
  const bool has_360 = std::abs(t.angle_deg[last] - 360.0) <= kAngleMatchDeg;
  if (!has_360 && 360.0 - t.angle_deg[last] > kMaxTableGapDeg) {
    throw_input_error(row(last, 1),
                      "a last cam angle within " + format_number(kMaxTableGapDeg) +
                          " deg of 360 (a whole-cam table covers 0-360 deg)",
                      format_number(t.angle_deg[last]));
  }
  const double q = rounding_m ? *rounding_m : t.detected_rounding_m;
  const double y0 = t.lift_m.front();
  double allowed = 2.0 * q + 1e-12;  // two roundings
  if (!has_360) {
    const double slope_first = std::abs(t.lift_m[1] - y0) / (t.angle_deg[1] - t.angle_deg[0]);
    const double slope_last =
        std::abs(t.lift_m[last] - t.lift_m[last - 1]) / (t.angle_deg[last] - t.angle_deg[last - 1]);
    allowed += 2.0 * std::max(slope_first, slope_last) * (360.0 - t.angle_deg[last]);
  }
  if (std::abs(t.lift_m[last] - y0) > allowed) {
    throw_input_error(row(last, 2),
                      "a whole-cam table that closes: the lift at " + format_number(t.angle_deg[last]) + " deg within " +
                          format_readable(allowed) + " m of the lift at 0 deg, " + format_readable(y0, 10) + " m",
                      format_readable(t.lift_m[last], 10) + " m");
  }
  const std::size_t kept = has_360 ? last : rows;  // a 360 row is the 0 row again
  // Table angle a is at cam angle a + start_deg; those at or past 360 wrap.
  std::size_t first = kept;
  for (std::size_t i = 0; i < kept; ++i) {
    if (t.angle_deg[i] + start_deg >= 360.0 - kAngleMatchDeg) {
      first = i;
      break;
    }
  }
  const double zero_at = first < kept ? t.angle_deg[first] + start_deg - 360.0 : 0.0;
  if (first == kept || std::abs(zero_at) > kAngleMatchDeg) {
    const double wanted = 360.0 - start_deg;
    throw_input_error("program.table_start_deg",
                      "a cam angle that puts a row of " + t.source + " at cam angle 0 (table angle 360 - " +
                          "program.table_start_deg = " + format_readable(wanted) + " deg a tabulated angle)",
                      format_number(start_deg) + " (the table has no row at " + format_readable(wanted) + " deg)");
  }
  LiftTable turned;
  turned.source = t.source;
  turned.detected_rounding_m = t.detected_rounding_m;
  for (std::size_t k = 0; k < kept; ++k) {
    const std::size_t i = (first + k) % kept;
    const double cam = i >= first ? t.angle_deg[i] + start_deg - 360.0 : t.angle_deg[i] + start_deg;
    turned.angle_deg.push_back(k == 0 ? 0.0 : cam);
    turned.lift_m.push_back(t.lift_m[i]);
    turned.line.push_back(t.line[i]);
  }
  return turned;
}

LiftTable read_program_table(const Case& c) {
  const std::string& path = c.files.program_table;
  LiftTable t = read_lift_table_file(path, "program.table_file");
  const ProgramSpec& p = c.model.program;
  if (t.angle_deg.empty()) return t;  // the fit refuses too few rows
  const std::size_t last = t.angle_deg.size() - 1;
  if (t.angle_deg.size() >= kMinTableRows && t.angle_deg[last] >= kRadiansLastMin &&
      t.angle_deg[last] <= kRadiansLastMax) {
    throw_input_error(at_row(path, t.line[last], 1), "cam angles in deg covering 0-360 under the header cam_angle_deg",
                      "angles " + format_number(t.angle_deg.front()) + " to " + format_number(t.angle_deg[last]) +
                          ": these look like radians (write degrees)");
  }
  t = turn_lift_table(t, c.files.program_table_start_deg.value_or(0.0), p.table_rounding_m);
  // The program starts on the base circle (lift 0 at cam angle 0) and
  // closes there (docs/model.md section 5.3), to within the table's level
  // tolerance max(3 q, 1e-9 m). The fitted lift at the 0 row is within
  // sqrt(SM) dy of the row (its chi-square is at most SM; the larger
  // default, 4 N, when SM is not given), and a held dwell within 3 q of its
  // rows: a 0 row further than twice that from 0 can only be refused by the
  // program, so it is refused here, where the message can say why.
  const double q = p.table_rounding_m ? *p.table_rounding_m : t.detected_rounding_m;
  const double dy = std::max(q / std::sqrt(12.0), 1e-15);
  const double sm = p.table_smoothing ? *p.table_smoothing : 4.0 * static_cast<double>(t.angle_deg.size());
  const double allowed = std::max(3.0 * q, 1e-9) + 2.0 * std::max(3.0 * q, std::sqrt(sm) * dy);
  if (std::abs(t.lift_m.front()) > allowed) {
    throw_input_error(at_row(path, t.line.front(), 2),
                      "the lift at cam angle 0 on the base circle, 0 m within " + format_readable(allowed) +
                          " m (a lift event that crosses 0 deg: set program.table_start_deg, the cam angle of the "
                          "table's 0 deg, to put the base circle at cam angle 0)",
                      format_readable(t.lift_m.front(), 10) + " m");
  }
  return t;
}

WorkLoadTable parse_work_load_text(const std::string& text, const std::string& source) {
  const CsvColumns csv = parse_named_columns(
      text, source, {{"cam_angle_deg"}, {"work_load_N"}}, "a header line 'cam_angle_deg,work_load_N'",
      [](std::size_t i) { return i == 0 ? "a cam angle in deg" : "a work load in N"; });
  check_angles(csv.lines, source, 0.0);
  WorkLoadTable t;
  for (std::size_t i = 0; i < csv.lines.size(); ++i) {
    const CsvLine& row = csv.lines[i];
    if (row.values[0] >= 360.0) {
      // The table is periodic: a closing 360 row is its first again, equal
      // within the rounding of the two as written.
      const CsvLine& first = csv.lines.front();
      const double rounding = std::max(written_quantum(first.fields[1]), written_quantum(row.fields[1]));
      const bool closing = i + 1 == csv.lines.size() && first.values[0] == 0.0;
      if (!closing) {
        throw_input_error(at_row(source, row.line, 1),
                          "a cam angle in [0, 360) deg, or 360 closing a table that starts at 0 (the table repeats "
                          "every turn)",
                          format_number(row.values[0]));
      }
      if (std::abs(row.values[1] - first.values[1]) > 0.5 * rounding * (1.0 + 1e-9)) {
        throw_input_error(at_row(source, row.line, 2),
                          "the work load of the 0 deg row, " + format_number(first.values[1]) +
                              " N (a 360 deg row closes the turn: it repeats the first)",
                          format_number(row.values[1]));
      }
      break;  // the first row stands for it
    }
    t.angle_deg.push_back(row.values[0]);
    t.load_N.push_back(row.values[1]);
  }
  if (t.angle_deg.size() < 2) {
    throw_input_error(source, "at least 2 rows of cam angle in [0, 360) deg and work load in N",
                      std::to_string(t.angle_deg.size()) + " rows");
  }
  return t;
}

}  // namespace coscad
