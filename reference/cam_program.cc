#include "reference/cam_program.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "reference/input_error.h"
#include "reference/lift_table.h"

namespace coscad {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

const char* segment_kind_name(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::dwell: return "dwell";
    case SegmentKind::rise: return "rise";
    case SegmentKind::return_: return "return";
  }
  return "?";
}

LiftValues table_curve_at(const TableCurve& table, double theta_rad) { return table.at(theta_rad); }

namespace {
// The given table breaks in [start, end] deg (a fit's own range).
std::vector<double> breaks_within(const std::vector<double>& deg, double start, double end) {
  constexpr double kAngleMatchDeg = 1e-6;  // as lift_table.cc's
  std::vector<double> out;
  for (double b : deg) {
    if (b >= start - kAngleMatchDeg && b <= end + kAngleMatchDeg) out.push_back(b);
  }
  return out;
}
}  // namespace

namespace {
// Dwells found in a table: the fitted lift stays within this many roundings
// (a rounded table of a constant reads one value, its fit wanders by less
// than a rounding), over at least kMinFoundDwellDeg (shorter flats are the
// top of a nose or the turn of a ramp, not dwells).
constexpr double kDwellRoundings = 3.0;
constexpr double kMinFoundDwellDeg = 15.0;
// Level tolerance of a table program: the fit's own rounding-level wander
// (1e-9 m for tables written with every digit).
double table_level_tolerance(const TableFitSummary& f) { return std::max(kDwellRoundings * f.rounding_m, 1e-9); }
}  // namespace

namespace {
// A table's own motion at one of its ends, estimated from its rows: a cubic
// fitted by least squares to the rows within `window_deg` on the inner
// side of `at_deg` (inward = +1: after it, -1: before), with the standard
// deviations of its slope and curvature at `at_deg` from the rows' error dy.
struct RowMotion {
  bool ok = false;
  double ds = 0.0, d2s = 0.0;        // m/rad, m/rad^2
  double ds_sd = 0.0, d2s_sd = 0.0;  // their standard deviations
};

RowMotion row_motion(const LiftTable& t, double at_deg, double window_deg, int inward, double dy) {
  std::vector<double> x, y;
  const double w = window_deg * kDegToRad;
  for (std::size_t k = 0; k < t.angle_deg.size(); ++k) {
    const double d = (t.angle_deg[k] - at_deg) * inward;
    if (d >= -1e-9 && d <= window_deg + 1e-9) {
      x.push_back(d * kDegToRad / w);  // in [0, 1]: a well-conditioned basis
      y.push_back(t.lift_m[k]);
    }
  }
  RowMotion out;
  if (x.size() < 8) return out;
  // Normal equations of s = c0 + c1 x + c2 x^2 + c3 x^3, and the inverse of
  // their matrix (Gauss-Jordan, 4 x 4) for the coefficients' variances.
  double a[4][8] = {};
  double b[4] = {};
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double p[4] = {1.0, x[k], x[k] * x[k], x[k] * x[k] * x[k]};
    for (int r = 0; r < 4; ++r) {
      b[r] += p[r] * y[k];
      for (int c = 0; c < 4; ++c) a[r][c] += p[r] * p[c];
    }
  }
  for (int r = 0; r < 4; ++r) a[r][4 + r] = 1.0;
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r) if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    if (a[pivot][col] == 0.0) return out;
    for (int c = 0; c < 8; ++c) std::swap(a[col][c], a[pivot][c]);
    std::swap(b[col], b[pivot]);
    const double inv = 1.0 / a[col][col];
    for (int c = 0; c < 8; ++c) a[col][c] *= inv;
    b[col] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == col || a[r][col] == 0.0) continue;
      const double f = a[r][col];
      for (int c = 0; c < 8; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  // d/dtheta = inward / w d/dx at x = 0.
  out.ok = true;
  out.ds = inward * b[1] / w;
  out.d2s = 2.0 * b[2] / (w * w);
  out.ds_sd = dy * std::sqrt(a[1][5]) / w;
  out.d2s_sd = 2.0 * dy * std::sqrt(a[2][6]) / (w * w);
  return out;
}

// Thresholds of a table's motion where its fit holds it at rest, in the
// segment's own units (travel / beta^k): 1e-2 of the velocity unit (the
// table-end threshold of check_continuity), and the acceleration unit
// itself. The acceleration estimate is the looser: next to a short ramp the
// periodic fit's smoothing leaves a fraction of the ramp's acceleration at a
// true rest (the valve cam's 60 deg: 0.35 of the main rise's unit), while
// a cut into the ramp (63 deg) reads 1.4 units and 2.3 % in velocity.
constexpr double kRestVelocity = 1e-2, kRestAcceleration = 1.0;
// A motion estimated from rows counts only beyond this many of its
// standard deviations (rounding noise never warns), and its velocity beyond
// 1.5e-2 of the unit: over a window of 10 % of the segment the cubic's own
// bias on a 4-5-6-7 law from rest is 0.8e-2 of the unit (1 um rows every
// 0.5 deg over 90 deg; a table cut 5 deg into that law reads 1.8e-2).
constexpr double kRowSigmas = 5.0, kRowVelocity = 1.5e-2, kRowWindow = 0.10;

std::string rest_end_warning(const std::string& table, const std::string& where, double ds, double d2s,
                             const char* estimate) {
  char buffer[3][32];
  std::snprintf(buffer[0], sizeof buffer[0], "%.4g", ds);
  std::snprintf(buffer[1], sizeof buffer[1], "%.4g", d2s);
  return "the lift table " + table + " moves " + where + " (velocity " + buffer[0] + " m/rad, acceleration " +
         buffer[1] + " m/rad^2 " + estimate +
         ") where its fit is held at rest: the fit bends the lift to rest there, an acceleration spike; "
         "start and end a table segment where the cam is at rest";
}
}  // namespace

// Whole-cam table without segments: dwell where the fitted lift is
// constant within the tolerance, rise where it increases, return where it
// decreases (split at its turning points).
void CamProgram::add_segments_from_table(const ProgramSpec& spec) {
  const TableCurve& curve = *tables_.front();
  const std::vector<double>& deg = curve.knot_angles_deg();
  std::vector<double> s = curve.fitted_at_knots();
  std::vector<double> angles = deg;
  angles.push_back(360.0);
  s.push_back(s.front());
  const double tol = table_level_tolerance(curve.summary());
  const std::size_t n = angles.size();
  // Dwell runs, greedy from the left.
  std::vector<std::pair<std::size_t, std::size_t>> dwells;
  for (std::size_t i = 0; i + 1 < n;) {
    double lo = s[i], hi = s[i];
    std::size_t j = i;
    while (j + 1 < n && std::max(hi, s[j + 1]) - std::min(lo, s[j + 1]) <= tol) {
      ++j;
      lo = std::min(lo, s[j]);
      hi = std::max(hi, s[j]);
    }
    if (angles[j] - angles[i] >= kMinFoundDwellDeg) {
      dwells.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  std::vector<SegmentSpec> found;
  auto add = [&](SegmentKind kind, std::size_t end) { found.emplace_back(kind, angles[end], "table"); };
  // Moving stretch [a, b]: cut at each turning point (a reversal by more
  // than the tolerance from the running extreme).
  auto moving = [&](std::size_t a, std::size_t b) {
    if (a >= b) return;
    std::size_t extreme = a;
    int direction = 0;  // +1 rising, -1 falling
    for (std::size_t k = a + 1; k <= b; ++k) {
      if (direction == 0) {
        if (std::abs(s[k] - s[a]) > tol) direction = s[k] > s[a] ? 1 : -1, extreme = k;
        continue;
      }
      if ((direction > 0 && s[k] >= s[extreme]) || (direction < 0 && s[k] <= s[extreme])) {
        extreme = k;
      } else if (std::abs(s[k] - s[extreme]) > tol) {
        add(direction > 0 ? SegmentKind::rise : SegmentKind::return_, extreme);
        direction = -direction;
        extreme = k;
      }
    }
    add(direction >= 0 ? SegmentKind::rise : SegmentKind::return_, b);
  };
  std::size_t at = 0;
  for (const auto& [i, j] : dwells) {
    moving(at, i);
    add(SegmentKind::dwell, j);
    at = j;
  }
  moving(at, n - 1);
  (void)spec;
  segments_spec_ = std::move(found);
}

bool CamProgram::fit_table_stretches(const ProgramSpec& spec) {
  const std::vector<SegmentSpec>& segs = segments_spec_;
  const std::size_t n = segs.size();
  if (n < 2 || (segs.front().kind != SegmentKind::dwell && segs.back().kind != SegmentKind::dwell)) return false;
  const LiftTable& t = *spec.table;
  const double tol = table_level_tolerance(tables_.front()->summary());
  stretch_of_.assign(n, nullptr);
  dwell_level_.assign(n, 0.0);
  // Dwells: the mean of their rows, each of which must hold it.
  double start = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (segs[i].kind == SegmentKind::dwell) {
      double sum = 0.0;
      std::vector<std::size_t> rows;
      for (std::size_t k = 0; k < t.angle_deg.size(); ++k) {
        if (t.angle_deg[k] >= start - 1e-6 && t.angle_deg[k] <= segs[i].end_deg + 1e-6) rows.push_back(k);
      }
      if (segs[i].end_deg >= 360.0 - 1e-6 && t.angle_deg.back() < 360.0 - 1e-6) rows.push_back(0);  // the wrap row
      for (std::size_t k : rows) sum += t.lift_m[k];
      const double level = rows.empty() ? tables_.front()->at(start * kDegToRad).s : sum / static_cast<double>(rows.size());
      for (std::size_t k : rows) {
        if (std::abs(t.lift_m[k] - level) > tol) {
          throw_input_error(t.source + ":" + std::to_string(t.line[k]) + ": field 2",
                            "a lift within " + format_readable(tol) + " m of the level " + format_readable(level, 10) +
                                " m of the dwell program.segment[" + std::to_string(i + 1) + "] (" +
                                format_number(start) + "-" + format_number(segs[i].end_deg) + " deg)",
                            format_readable(t.lift_m[k], 10) + " m");
        }
      }
      dwell_level_[i] = level;
    }
    start = segs[i].end_deg;
  }
  // A dwell split across 0 deg is one dwell: one level.
  if (segs.front().kind == SegmentKind::dwell && segs.back().kind == SegmentKind::dwell) {
    dwell_level_.front() = dwell_level_.back() = 0.5 * (dwell_level_.front() + dwell_level_.back());
  }
  std::vector<std::shared_ptr<const TableCurve>> stretches;
  start = 0.0;
  for (std::size_t i = 0; i < n;) {
    if (segs[i].kind == SegmentKind::dwell) {
      start = segs[i].end_deg;
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && segs[j + 1].kind != SegmentKind::dwell) ++j;
    const double before = dwell_level_[(i + n - 1) % n], after = dwell_level_[(j + 1) % n];
    std::shared_ptr<const TableCurve> curve;
    try {
      const std::vector<double> breaks = breaks_within(spec.table_breaks_deg, start, segs[j].end_deg);
      curve = std::make_shared<const TableCurve>(t, false, start, segs[j].end_deg, spec.table_rounding_m,
                                                 spec.table_smoothing, before, after, breaks, "program.table_breaks_deg",
                                                 spec.table_fit);
    } catch (const InputError& e) {
      throw InputError("program.segment[" + std::to_string(i + 1) + "]: " + e.what());
    }
    stretches.push_back(curve);
    for (std::size_t k = i; k <= j; ++k) stretch_of_[k] = curve;
    // The table's own motion where this rest-to-rest fit starts and ends,
    // read off the periodic fit of the whole table (tables_.front()).
    const TableCurve& whole = *tables_.front();
    for (const auto& [k, at_deg] : {std::pair{i, start}, std::pair{j, segs[j].end_deg}}) {
      const double seg_start = k == 0 ? 0.0 : segs[k - 1].end_deg;
      const double beta = (segs[k].end_deg - seg_start) * kDegToRad;
      const double travel = std::abs(whole.at(segs[k].end_deg * kDegToRad).s - whole.at(seg_start * kDegToRad).s);
      const LiftValues v = whole.at(at_deg * kDegToRad);
      if (std::abs(v.ds) > kRestVelocity * travel / beta || std::abs(v.d2s) > kRestAcceleration * travel / (beta * beta)) {
        char angle[32];
        std::snprintf(angle, sizeof angle, "%.6g", at_deg);
        warnings_.push_back(rest_end_warning(t.source, std::string("at ") + angle + " deg, the " +
                                                           (k == i ? "start" : "end") + " of program.segment[" +
                                                           std::to_string(k + 1) + "]",
                                             v.ds, v.d2s, "in the table's periodic fit"));
      }
    }
    start = segs[j].end_deg;
    i = j + 1;
  }
  tables_ = std::move(stretches);
  // A given break must fall in a stretch: a dwell is held at its level.
  for (std::size_t b = 0; b < spec.table_breaks_deg.size(); ++b) {
    const double deg = spec.table_breaks_deg[b];
    bool inside = false;
    for (const auto& curve : tables_) {
      inside |= deg >= curve->summary().start_deg - 1e-6 && deg <= curve->summary().end_deg + 1e-6;
    }
    if (!inside) {
      throw_input_error("program.table_breaks_deg[" + std::to_string(b + 1) + "]",
                        "a cam angle in a rise or return of the given segments, ends included (a dwell is held at its level)",
                        format_number(deg) + " deg");
    }
  }
  return true;
}

CamProgram::CamProgram(const ProgramSpec& spec) {
  const bool whole_table = spec.motion == "table";
  if (!whole_table && !(std::isfinite(spec.lift_m) && spec.lift_m > 0.0 && spec.lift_m <= 1.0)) {
    throw_input_error("program.lift_m", "a lift in (0, 1] m", format_number(spec.lift_m));
  }
  level_tolerance_ = 1e-9 * spec.lift_m;  // rounding of typed lifts
  segments_spec_ = spec.segments;
  if (whole_table) {
    if (!spec.table) {
      throw_input_error("program.table_file", "the path of a lift table CSV for program.motion = table", "none");
    }
    // Given breaks: the periodic fit takes them all; a fit per stretch takes
    // those of its stretch (one inside a dwell is refused there).
    const bool periodic_fit = spec.segments.size() < 2 || (spec.segments.front().kind != SegmentKind::dwell &&
                                                           spec.segments.back().kind != SegmentKind::dwell);
    if (periodic_fit && spec.table_fit == TableSpline::quintic) {
      throw_input_error("program.table_fit",
                        "cubic for a whole-cam table fitted over the whole cam (its segments found, or none of them a "
                        "dwell); the quintic fit is for strokes fitted from rest to rest: give segments with dwells",
                        "quintic");
    }
    tables_.push_back(std::make_shared<const TableCurve>(*spec.table, true, 0.0, 360.0, spec.table_rounding_m,
                                                         spec.table_smoothing, std::nullopt, std::nullopt,
                                                         periodic_fit ? std::span<const double>(spec.table_breaks_deg)
                                                                      : std::span<const double>()));
    level_tolerance_ = table_level_tolerance(tables_.front()->summary());
    // A whole-cam table sets every segment's lift: a segment's own motion,
    // travel or table would be ignored, so it is refused.
    for (std::size_t i = 0; i < spec.segments.size(); ++i) {
      const SegmentSpec& s = spec.segments[i];
      const std::string key = "program.segment[" + std::to_string(i + 1) + "]";
      if (!s.motion.empty() && s.motion != "table") {
        throw_input_error(key + ".motion", "no motion of its own (program.motion = table: every segment reads the table)",
                          "'" + s.motion + "'");
      }
      if (s.lift_m != 0.0) {
        throw_input_error(key + ".lift_m", "no travel of its own (program.motion = table: the table sets it)",
                          format_number(s.lift_m));
      }
      if (s.table) {
        throw_input_error(key + ".table_file", "no table of its own (program.motion = table reads program.table_file)",
                          "'" + s.table->source + "'");
      }
    }
    if (spec.segments.empty()) add_segments_from_table(spec);
    else fit_table_stretches(spec);
  }
  if (segments_spec_.empty()) {
    throw_input_error("program.segment", "at least one segment covering 0-360 deg", "none");
  }
  double start_deg = 0.0;
  double level = 0.0;
  for (std::size_t i = 0; i < segments_spec_.size(); ++i) {
    const SegmentSpec& s = segments_spec_[i];
    const std::string key = "program.segment[" + std::to_string(i + 1) + "]";
    if (!(std::isfinite(s.end_deg) && s.end_deg > start_deg && s.end_deg <= 360.0)) {
      throw_input_error(key + ".end_deg",
                        "an angle in (" + format_number(start_deg) + ", 360] deg (after the previous end)",
                        format_number(s.end_deg));
    }
    Segment seg{s.kind, start_deg * kDegToRad, s.end_deg * kDegToRad, level, 0.0, nullptr, nullptr};
    const std::string& motion = s.motion.empty() ? spec.motion : s.motion;
    if (whole_table && !stretch_of_.empty()) {
      seg.table = stretch_of_[i];  // null on a dwell: held at its level
      seg.start_level_m = seg.table ? seg.table->at(seg.start_rad).s : dwell_level_[i];
      level = seg.table ? seg.table->at(seg.end_rad).s : dwell_level_[i];
      seg.travel_m = s.kind == SegmentKind::dwell ? 0.0 : std::abs(level - seg.start_level_m);
    } else if (whole_table) {
      seg.table = tables_.front();
      seg.start_level_m = seg.table->at(seg.start_rad).s;
      level = seg.table->at(seg.end_rad).s;
      seg.travel_m = s.kind == SegmentKind::dwell ? 0.0 : std::abs(level - seg.start_level_m);
    } else if (motion == "table") {
      if (!s.table) throw_input_error(key + ".table_file", "the path of a lift table CSV for motion = table", "none");
      try {
        const bool own = !s.table_breaks_deg.empty();
        const std::vector<double> breaks = own ? s.table_breaks_deg : breaks_within(spec.table_breaks_deg, start_deg, s.end_deg);
        seg.table = std::make_shared<const TableCurve>(*s.table, false, start_deg, s.end_deg, spec.table_rounding_m,
                                                       s.table_smoothing ? s.table_smoothing : spec.table_smoothing, level,
                                                       std::nullopt, breaks,
                                                       own ? key + ".table_breaks_deg" : "program.table_breaks_deg",
                                                       spec.table_fit);
      } catch (const InputError& e) {
        throw InputError(key + ": " + e.what());
      }
      tables_.push_back(seg.table);
      level_tolerance_ = std::max(level_tolerance_, table_level_tolerance(seg.table->summary()));
      check_table_rest_ends(*s.table, i, start_deg, s.end_deg, seg.table->summary().dy_m);
      level = seg.table->at(seg.end_rad).s;
      const double travel = level - seg.start_level_m;
      seg.travel_m = std::abs(travel);
      const bool fits = s.kind == SegmentKind::dwell ? seg.travel_m <= level_tolerance_
                        : s.kind == SegmentKind::rise ? travel > 0.0 : travel < 0.0;
      if (!fits) {
        throw_input_error(key, std::string("a table that ") + (s.kind == SegmentKind::dwell ? "holds its level" :
                                                               s.kind == SegmentKind::rise ? "ends above its start" : "ends below its start") +
                                   " (kind " + segment_kind_name(s.kind) + ")",
                          "a change of " + format_readable(travel) + " m in " + s.table->source);
      }
    } else if (s.kind != SegmentKind::dwell) {
      const double travel = s.lift_m == 0.0 ? spec.lift_m : s.lift_m;
      if (!(std::isfinite(travel) && travel > 0.0 && travel <= 1.0)) {
        throw_input_error(key + ".lift_m", "a travel in (0, 1] m", format_number(travel));
      }
      seg.travel_m = travel;
      const std::vector<double>& coefficients =
          s.polynomial_coefficients.empty() ? spec.polynomial_coefficients : s.polynomial_coefficients;
      try {
        seg.law = make_motion_law(motion, coefficients);
      } catch (const InputError& e) {
        throw InputError(key + "." + e.what());
      }
      level += s.kind == SegmentKind::rise ? travel : -travel;
    }
    if (level < -level_tolerance_) {
      throw_input_error(key, "a lift that stays at or above the base circle (s >= 0 m)",
                        "s = " + format_readable(level) + " m at its end");
    }
    max_level_ = std::max(max_level_, std::max(level, seg.start_level_m));
    segments_.push_back(seg);
    start_deg = s.end_deg;
  }
  if (start_deg != 360.0) {
    throw_input_error("program.segment", "segments covering 0-360 deg (last end_deg = 360)",
                      "last end_deg = " + format_number(start_deg));
  }
  if (std::abs(level) > level_tolerance_) {
    throw_input_error("program.segment", "a closed program (total rise = total return)",
                      "final lift " + format_readable(level) + " m");
  }
  for (const Segment& seg : segments_) {
    const double beta = seg.end_rad - seg.start_rad;
    const double h = seg.kind == SegmentKind::rise ? seg.travel_m : -seg.travel_m;
    pieces_.push_back({seg.end_rad, seg.start_rad, 1.0 / beta, h / beta, h / (beta * beta),
                       h / (beta * beta * beta), h, seg.start_level_m, seg.law.get(),
                       seg.law ? seg.law->closed_form() : ClosedForm{}, seg.table.get()});
  }
  check_continuity();
}

std::vector<TableFitSummary> CamProgram::table_fits() const {
  std::vector<TableFitSummary> v;
  for (const auto& t : tables_) v.push_back(t->summary());
  return v;
}

// A user polynomial or a segment table must start and end at rest where
// its neighbours are at rest: report the steps in velocity and acceleration
// at its ends.
void CamProgram::check_continuity() {
  const std::size_t n = segments_.size();
  if (n < 2) return;
  auto own = [&](std::size_t i) {
    const Segment& s = segments_[i];
    return (s.law && s.law->name() == "user_polynomial") || (s.table && !tables_.front()->summary().periodic) ||
           (s.table && s.table != segments_[(i + n - 1) % n].table);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    if (!own(i) && !own(prev)) continue;
    if (segments_[i].table && segments_[i].table == segments_[prev].table) continue;  // one smooth curve
    const LiftValues left = piece_at(pieces_[prev], pieces_[prev].end_rad);
    const LiftValues right = piece_at(pieces_[i], pieces_[i].start_rad);
    // Thresholds, of the larger segment's own velocity and acceleration
    // units (travel / beta^k): 1e-6 for polynomials, far above rounding
    // (1e-15) and far below any step a designer would accept unknowingly;
    // at a table's end the fit of rounded rows leaves steps of its noise
    // (a 1 um table over 90 deg: 5e-4 of the velocity unit, 5e-2 of the
    // acceleration unit), so there 1e-2 and 0.2.
    const bool table_end = (segments_[i].table != nullptr) || (segments_[prev].table != nullptr);
    const double rel_v = table_end ? 1e-2 : 1e-6, rel_a = table_end ? 0.2 : 1e-6;
    double unit_v = 0.0, unit_a = 0.0;
    for (std::size_t k : {prev, i}) {
      const double beta = segments_[k].end_rad - segments_[k].start_rad;
      unit_v = std::max(unit_v, segments_[k].travel_m / beta);
      unit_a = std::max(unit_a, segments_[k].travel_m / (beta * beta));
    }
    const double dv = right.ds - left.ds, da = right.d2s - left.d2s;
    char buffer[3][32];
    std::snprintf(buffer[0], sizeof buffer[0], "%.6g", segments_[i].start_rad / kDegToRad);
    std::snprintf(buffer[1], sizeof buffer[1], "%.4g", dv);
    std::snprintf(buffer[2], sizeof buffer[2], "%.4g", da);
    const std::string where = std::string("at ") + buffer[0] + " deg (end of program.segment[" +
                              std::to_string(prev + 1) + "], start of program.segment[" + std::to_string(i + 1) + "])";
    if (std::abs(dv) > rel_v * unit_v) {
      warnings_.push_back(std::string("the lift velocity jumps by ") + buffer[1] + " m/rad " + where +
                          ": a velocity step is an impact on the follower");
    }
    if (std::abs(da) > rel_a * unit_a) {
      warnings_.push_back(std::string("the lift acceleration jumps by ") + buffer[2] + " m/rad^2 " + where +
                          ": an acceleration step is a force step");
    }
  }
}

// A segment table's rows against the rest its fit imposes at both ends:
// the motion of the rows within 10 % of the segment (at least 8 rows) of
// each end, warned when beyond the rest thresholds and beyond kRowSigmas
// of its own rounding noise.
void CamProgram::check_table_rest_ends(const LiftTable& t, std::size_t index, double start_deg, double end_deg,
                                       double dy) {
  double spacing = 360.0;
  for (std::size_t k = 1; k < t.angle_deg.size(); ++k) spacing = std::min(spacing, t.angle_deg[k] - t.angle_deg[k - 1]);
  const double window = std::max(kRowWindow * (end_deg - start_deg), 7.0 * spacing);
  const double beta = (end_deg - start_deg) * kDegToRad;
  double lo = t.lift_m.front(), hi = lo;
  for (double y : t.lift_m) lo = std::min(lo, y), hi = std::max(hi, y);
  const double travel = hi - lo;
  for (int side : {+1, -1}) {
    const double at = side > 0 ? start_deg : end_deg;
    const RowMotion m = row_motion(t, at, window, side, dy);
    if (!m.ok) continue;
    const bool moves =
        (std::abs(m.ds) > std::max(kRowVelocity * travel / beta, kRowSigmas * m.ds_sd)) ||
        (std::abs(m.d2s) > std::max(kRestAcceleration * travel / (beta * beta), kRowSigmas * m.d2s_sd));
    if (!moves) continue;
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.6g", at);
    warnings_.push_back(rest_end_warning(t.source, std::string("at ") + angle + " deg, the " +
                                                       (side > 0 ? "start" : "end") + " of program.segment[" +
                                                       std::to_string(index + 1) + "]",
                                         m.ds, m.d2s, "from its rows"));
  }
}

bool CamProgram::is_upper_dwell(std::size_t index) const {
  const Segment& s = segments_[index];
  return s.kind == SegmentKind::dwell && max_level_ > 0.0 &&
         std::abs(s.start_level_m - max_level_) <= level_tolerance_;
}

std::vector<double> CamProgram::acceleration_discontinuities() const {
  std::vector<double> out;
  auto scale = [](const Segment& seg) {  // travel / beta^2, the law's acceleration unit
    const double b = seg.end_rad - seg.start_rad;
    return seg.travel_m / (b * b);
  };
  // A law's end acceleration is computed, so a zero comes out as rounding
  // (the cycloid's 2 pi sin(2 pi) is -2.4e-16, not 0). A step is a jump of
  // more than 1e-9 of the acceleration unit: rounding stays below 1e-15 of
  // it and every real step of the thesis laws is of order one.
  constexpr double kStepRelative = 1e-9;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const double beta = s.end_rad - s.start_rad;
    // The start of this segment against the end of the previous one.
    const std::size_t p = (i + segments_.size() - 1) % segments_.size();
    const Segment& prev = segments_[p];
    if (!(s.table && s.table == prev.table)) {  // one fitted curve is C2 across its segments
      const double unit = std::max(scale(prev), scale(s));
      const double before = piece_at(pieces_[p], pieces_[p].end_rad).d2s;
      const double after = piece_at(pieces_[i], pieces_[i].start_rad).d2s;
      if (std::abs(before - after) > kStepRelative * unit) out.push_back(s.start_rad);
    }
    if (s.law) {
      for (double u : s.law->acceleration_steps()) out.push_back(s.start_rad + u * beta);
    }
  }
  // The steps a fitted table honours (one at a stretch's end is a segment
  // boundary, which the comparison above misses: the table reads the
  // dwell's S'' = 0 at the end itself). One entry per angle.
  constexpr double kSameAngleRad = 1e-9;
  for (const auto& table : tables_) {
    for (double b : table->break_angles_rad()) {
      const bool known = std::any_of(out.begin(), out.end(), [&](double o) {
        const double d = std::abs(wrap_angle(o) - wrap_angle(b));
        return std::min(d, 2.0 * std::numbers::pi - d) <= kSameAngleRad;
      });
      if (!known) out.push_back(b);
    }
  }
  return out;
}

}  // namespace coscad
