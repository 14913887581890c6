// Lift tables (a CAD export of a cam: cam angle against lift) turned into a
// smooth program: the table is fitted by the Reinsch smoothing spline
// (smoothing_spline.h), periodic over 360 degrees for a whole cam, rest to
// rest (S' = S'' = 0 at both ends) over one segment or one stretch of
// motion between dwells, and the fitted curve is the lift with its
// derivatives (docs/model.md section 5.4; docs/lift-tables.md: the smoothing
// and the segment ends).
//
// Smoothing. Each tabulated lift carries the error of its rounding: a value
// rounded to a quantum q is off by a uniform error of standard deviation
// dy = q / sqrt(12). With that dy the chi-square of the true curve is about
// the number of points N, so the default SM = N asks for a curve that departs
// from the table no more than the rounding does, and is otherwise as smooth as
// possible (a rest-to-rest fit defaults to 4 N: docs/model.md R38). q is
// the table's stated rounding (program.table_rounding_m) or the one its
// decimals show (a lift written with three decimals in mm: 1 um).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "reference/lift.h"
#include "reference/smoothing_spline.h"
#include "reference/table_breaks.h"
#include "reference/table_spline.h"

namespace coscad {

struct LiftTable {
  std::string source;               // the file, for messages
  std::vector<double> angle_deg;    // strictly increasing
  std::vector<double> lift_m;
  std::vector<int> line;            // file line of each row
  double detected_rounding_m = 0.0; // quantum of the written decimals
};

// A step of the acceleration in a table (docs/lift-tables.md, "Corners").
struct TableStep {
  double angle_deg = 0.0;
  double step_m_per_rad2 = 0.0;     // S''(after) - S''(before), estimated from the rows
  double step_sd_m_per_rad2 = 0.0;  // its standard deviation from the rounding
  bool given = false;               // program.table_breaks_deg; else found in the table
};

// How a table was fitted: what the output reports.
struct TableFitSummary {
  std::string source;
  bool periodic = false;       // whole cam
  double start_deg = 0.0, end_deg = 360.0;
  std::size_t rows = 0;        // table rows read in [start, end] (a periodic table's 360 row too)
  std::size_t points = 0;      // knots of the fit (a periodic table's 360 row is its 0 row)
  double rounding_m = 0.0;     // q
  bool rounding_stated = false;
  double dy_m = 0.0;           // q / sqrt(12)
  double smoothing = 0.0;      // SM
  bool smoothing_default = true;
  double smoothing_per_point = 1.0;  // the default's SM / N: 1 periodic, 4 rest to rest (2 quintic)
  TableSpline spline = TableSpline::cubic;
  // Steps the fit honours (continuous lift and slope, the step in S''), and
  // steps the rows show that the smooth fit rounds away (with their size).
  std::vector<TableStep> breaks;
  std::vector<TableStep> smoothed_steps;
  double max_deviation_m = 0.0;  // max |S(x_i) - y_i|
  double rms_deviation_m = 0.0;
};

// Work counter: the TableCurve fits this process has made (every thread);
// tests use it to see that each table is fitted once per run.
std::size_t table_fit_count();

class TableCurve {
 public:
  // Whole cam (periodic): the table covers 0-360 deg (first angle 0, last
  // within its largest spacing of 360, a 360 row equal to the 0 row within
  // the rounding) and closes. One segment: the rows inside [start, end] deg,
  // which the table must cover; the fit is at rest at both ends, at
  // start_level_m (the level the program reaches there; unset: the first
  // row's lift) and at end_level_m (unset: the last row's). breaks_deg:
  // given steps of the acceleration (in the fit's range; a rest-to-rest
  // fit's may be at its ends), besides those found in the rows. Throws
  // InputError naming the file and the line.
  TableCurve(const LiftTable& table, bool periodic, double start_deg, double end_deg,
             std::optional<double> rounding_m, std::optional<double> smoothing,
             std::optional<double> start_level_m, std::optional<double> end_level_m = std::nullopt,
             std::span<const double> breaks_deg = {}, const std::string& breaks_key = "program.table_breaks_deg",
             TableSpline spline = TableSpline::cubic);

  LiftValues at(double theta_rad) const;  // d3s from the spline's own S'''
  const TableFitSummary& summary() const { return summary_; }
  // The fitted lift at the table's rows (the segment finder reads these).
  const std::vector<double>& knot_angles_deg() const { return knot_deg_; }
  std::vector<double> fitted_at_knots() const;
  // The honoured steps' angles (radians), where S'' jumps; a rest-to-rest
  // fit's end steps too (S'' at the end itself reads the dwell's 0).
  std::vector<double> break_angles_rad() const;

 private:
  // Validates the given breaks, finds steps in the rows, estimates every
  // honoured step and takes its function off y (the spline fits the rest).
  void fit_steps(std::vector<double>& y, std::span<const double> breaks_deg, const std::string& breaks_key,
                 bool periodic, double start_deg, double end_deg, const std::vector<double>& x);
  // Steps the rows show that the fit does not honour (summary_.smoothed_steps).
  void report_smoothed_steps(const std::vector<double>& x, const std::vector<double>& y, bool periodic);
  LiftValues spline_values(double theta, const SplineValue& v) const;
  struct Step {
    StepFunction shape;
    double size;  // J
  };
  std::optional<SmoothingSpline> spline_;  // set by the constructor
  std::vector<Step> steps_;                // S = spline + sum J phi
  std::vector<StepCandidate> unhonoured_;  // found spikes below the honouring bounds
  std::vector<double> break_rad_;          // honoured steps, as fitted (unwrapped)
  std::vector<int> break_side_;            // 0 interior, +1 a rest fit's start, -1 its end
  TableFitSummary summary_;
  std::vector<double> knot_deg_;
};

// Fewest rows a table may have, and the largest spacing between rows.
constexpr std::size_t kMinTableRows = 8;
constexpr double kMaxTableGapDeg = 5.0;

}  // namespace coscad
