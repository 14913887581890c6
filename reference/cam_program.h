// Cam motion program: consecutive dwell, rise and return segments covering
// 0-360 degrees of cam angle (thesis section 5.4: D-R-D-R-D, D-R-R-D, R-R-R;
// docs/model.md section 5.3, with the upper dwell and the acceleration steps).
//
// A rise of travel h over beta radians starting at level L gives
// s = L + h f(u), u = (theta - theta_start)/beta, ds/dtheta = h f'(u)/beta,
// d2s/dtheta2 = h f''(u)/beta^2; a return gives s = L - h f(u). A dwell
// holds its level. The program starts at level 0 and must come back to it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reference/lift.h"
#include "reference/motion/closed_forms.h"
#include "reference/motion/motion_law.h"
#include "reference/table_spline.h"

namespace coscad {

// The stroke down is "return" in case files, JSON and the docs, and
// return_ here (return is a keyword); fall is its old name, kept for code
// written against it.
enum class SegmentKind { dwell, rise, return_, fall [[deprecated("use SegmentKind::return_")]] = return_ };

// "dwell", "rise", "return".
const char* segment_kind_name(SegmentKind kind);

struct LiftTable;   // lift_table.h
class TableCurve;   // lift_table.h
struct TableFitSummary;

struct SegmentSpec {
  SegmentSpec() = default;
  SegmentSpec(SegmentKind k, double end, std::string law = {}, double lift = 0.0)
      : kind(k), end_deg(end), motion(std::move(law)), lift_m(lift) {}
  SegmentKind kind = SegmentKind::dwell;
  double end_deg = 0.0;
  std::string motion;     // empty: the program's motion; "table": its own table
  double lift_m = 0.0;    // travel of a rise or return; 0: the program's lift
  // user_polynomial of this segment; empty: the program's coefficients.
  std::vector<double> polynomial_coefficients;
  // motion "table": its rows (the engine reads the file the case names).
  std::shared_ptr<const LiftTable> table;
  std::optional<double> table_smoothing;  // SM; unset: the program's, else the rows
  std::vector<double> table_breaks_deg;   // acceleration steps of its table; empty: the program's inside it
  std::optional<double> work_load_N;      // F_w on this segment; unset: the follower's
};

struct ProgramSpec {
  // A law of motion_law.h, or "table": the whole cam from `table`.
  std::string motion = "cycloidal";
  double lift_m = 0.0254;
  std::vector<double> polynomial_coefficients;  // for motion "user_polynomial"
  // A law program needs at least one; a whole-cam table without any finds
  // its own (dwell, rise, return from the fitted lift).
  std::vector<SegmentSpec> segments;
  std::shared_ptr<const LiftTable> table;  // motion "table": the rows (read by the engine)
  std::optional<double> table_smoothing;   // SM; unset: the number of rows
  std::optional<double> table_rounding_m;  // q; unset: read off the decimals
  std::vector<double> table_breaks_deg;    // given acceleration steps of the table(s), deg
  TableSpline table_fit = TableSpline::cubic;  // the rest-to-rest fits' spline
};

struct Segment {
  SegmentKind kind;
  double start_rad;
  double end_rad;
  double start_level_m;  // lift at the start of the segment
  double travel_m;       // h of a rise or return, 0 for a dwell
  MotionLawPtr law;      // null for a dwell and a table segment
  std::shared_ptr<const TableCurve> table;  // the fitted table the segment reads, if any
};

class CamProgram final : public LiftProfile {
 public:
  // Validates the spec (coverage of 0-360 deg, increasing ends, positive
  // travels, closure, lift never below the base circle); throws InputError.
  explicit CamProgram(const ProgramSpec& spec);

  LiftValues at(double theta_rad) const override;  // inline below
  // Segment ends where the acceleration differs on the two sides, and the
  // laws' interior steps.
  std::vector<double> acceleration_discontinuities() const override;
  std::size_t segment_index(double theta_rad) const;  // inline below
  const std::vector<Segment>& segments() const { return segments_; }
  // The segments as specified: given, or found in a whole-cam table.
  const std::vector<SegmentSpec>& segment_specs() const { return segments_spec_; }
  double max_level_m() const { return max_level_; }
  // A dwell held at the highest level of the program (the "upper dwell" of
  // Tables 6.3 and later).
  bool is_upper_dwell(std::size_t index) const;
  // The fitted tables, what they used and how far they depart from their
  // rows (empty without tables).
  std::vector<TableFitSummary> table_fits() const;
  // Steps in velocity or acceleration where a user polynomial or a segment
  // table meets its neighbours (one sentence each; the thesis laws' own
  // steps are not repeated here).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // What at() reads of a segment, precomputed from it: the law's
  // derivatives in u = (theta - start) / beta scale to theta by h / beta^k,
  // taken as products (no division in the right-hand side).
  struct Piece {
    double end_rad;
    double start_rad;
    double inverse_beta;  // 1 / (end_rad - start_rad)
    double h_per_beta;    // h / beta
    double h_per_beta2;   // h / beta^2
    double h_per_beta3;   // h / beta^3
    double h;       // +travel for a rise, -travel for a return
    double start_level_m;
    const MotionLaw* law;  // null for a dwell
    ClosedForm form;       // law->closed_form(): evaluated inline when it is one
    const TableCurve* table;  // a fitted table: read it instead
  };
  std::size_t piece_index(double w) const;  // w in [0, 2 pi)
  static LiftValues piece_at(const Piece& p, double w);
  void add_segments_from_table(const ProgramSpec& spec);
  // A whole-cam table with given segments that start or end with a dwell:
  // one rest-to-rest fit per stretch of motion between two dwells, the
  // dwells held at their rows' mean (docs/lift-tables.md, "Segment ends").
  // Returns false (the periodic fit is kept) when a stretch would cross 0 deg.
  bool fit_table_stretches(const ProgramSpec& spec);
  std::vector<std::shared_ptr<const TableCurve>> stretch_of_;  // per given segment; null for a dwell
  std::vector<double> dwell_level_;                          // per given segment
  void check_continuity();
  void check_table_rest_ends(const LiftTable& t, std::size_t index, double start_deg, double end_deg, double dy);

  std::vector<SegmentSpec> segments_spec_;  // given, or found in a whole-cam table
  std::vector<Segment> segments_;
  std::vector<Piece> pieces_;
  std::vector<std::shared_ptr<const TableCurve>> tables_;
  std::vector<std::string> warnings_;
  double max_level_ = 0.0;
  double level_tolerance_ = 0.0;  // upper dwell: levels this close to the highest
};

LiftValues table_curve_at(const TableCurve& table, double theta_rad);  // lift_table.h, out of line

// The lift evaluation is the model's innermost call: inline, and reading
// the precomputed pieces.
inline std::size_t CamProgram::piece_index(double w) const {
  const std::size_t last = pieces_.size() - 1;
  for (std::size_t i = 0; i < last; ++i) {
    if (w < pieces_[i].end_rad) return i;
  }
  return last;
}

inline std::size_t CamProgram::segment_index(double theta) const {
  return piece_index(wrap_angle(theta));
}

inline LiftValues CamProgram::at(double theta) const {
  const double w = wrap_angle(theta);
  return piece_at(pieces_[piece_index(w)], w);
}

inline LiftValues CamProgram::piece_at(const Piece& p, double w) {
  if (p.table) return table_curve_at(*p.table, w);
  if (!p.law) return {p.start_level_m, 0.0, 0.0, 0.0};
  const double u_raw = (w - p.start_rad) * p.inverse_beta;
  const double u = u_raw < 0.0 ? 0.0 : (1.0 < u_raw ? 1.0 : u_raw);  // std::clamp(u_raw, 0, 1)
  const MotionValues m = motion::law_values(p.form, *p.law, u);
  return {p.start_level_m + p.h * m.s, m.v * p.h_per_beta, m.a * p.h_per_beta2,
          m.j * p.h_per_beta3};
}

}  // namespace coscad
