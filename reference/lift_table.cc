#include "reference/lift_table.h"

#include <atomic>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "reference/input_error.h"

namespace coscad {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
// Angles typed in a table or a case file agree to this (deg): far below any
// table spacing, far above the rounding of a decimal angle.
constexpr double kAngleMatchDeg = 1e-6;
// A lift read twice (the 0 and 360 rows, a segment's first row and the level
// before it) agrees to two roundings: each is off by up to half a quantum,
// plus 1e-12 m for lifts written with every digit.
double two_roundings(double q) { return 2.0 * q + 1e-12; }

std::string row_at(const LiftTable& t, std::size_t i) {
  return t.source + ":" + std::to_string(t.line[i]);
}
}  // namespace

const char* table_spline_name(TableSpline s) { return s == TableSpline::quintic ? "quintic" : "cubic"; }

namespace {
std::atomic<std::size_t> fits_made{0};
}  // namespace

std::size_t table_fit_count() { return fits_made.load(std::memory_order_relaxed); }

TableCurve::TableCurve(const LiftTable& t, bool periodic, double start_deg, double end_deg,
                       std::optional<double> rounding_m, std::optional<double> smoothing,
                       std::optional<double> start_level_m, std::optional<double> end_level_m,
                       std::span<const double> breaks_deg, const std::string& breaks_key, TableSpline spline) {
  fits_made.fetch_add(1, std::memory_order_relaxed);
  if (periodic && spline == TableSpline::quintic) {
    throw_input_error("program.table_fit", "cubic for " + t.source +
                      " fitted over the whole cam (the quintic fit is for strokes fitted from rest to rest: a program "
                      "with dwells)", "quintic");
  }
  summary_.spline = spline;
  const std::size_t rows = t.angle_deg.size();
  if (rows < kMinTableRows) {
    throw_input_error(t.source, "at least " + std::to_string(kMinTableRows) + " data lines of cam angle and lift",
                      std::to_string(rows));
  }
  const double q = rounding_m ? *rounding_m : t.detected_rounding_m;
  summary_.source = t.source;
  summary_.periodic = periodic;
  summary_.start_deg = start_deg;
  summary_.end_deg = end_deg;
  summary_.rounding_m = q;
  summary_.rounding_stated = rounding_m.has_value();
  // dy > 0 is needed by the fit: a lift written with every digit has a
  // rounding of the last binary digit of its value at most.
  const double floor_dy = 1e-15;
  summary_.dy_m = std::max(q / std::sqrt(12.0), floor_dy);

  std::vector<double> x, y, dy;
  std::vector<std::size_t> used;  // table rows behind x
  if (periodic) {
    if (std::abs(t.angle_deg.front()) > kAngleMatchDeg) {
      throw_input_error(row_at(t, 0) + ": field 1", "the first cam angle 0 deg (a whole-cam table covers 0-360 deg)",
                        format_number(t.angle_deg.front()));
    }
    const std::size_t last = rows - 1;
    if (t.angle_deg[last] > 360.0 + kAngleMatchDeg) {
      throw_input_error(row_at(t, last) + ": field 1", "a cam angle in [0, 360] deg", format_number(t.angle_deg[last]));
    }
    const bool has_360 = std::abs(t.angle_deg[last] - 360.0) <= kAngleMatchDeg;
    if (!has_360 && 360.0 - t.angle_deg[last] > kMaxTableGapDeg) {
      throw_input_error(row_at(t, last) + ": field 1",
                        "a last cam angle within " + format_number(kMaxTableGapDeg) +
                            " deg of 360 (a whole-cam table covers 0-360 deg)",
                        format_number(t.angle_deg[last]));
    }
    // Closure: the 360 row repeats the 0 row; without one, the step across
    // the wrap stays within what the neighbouring slopes allow.
    const double y0 = t.lift_m.front();
    double allowed = two_roundings(q);
    if (!has_360) {
      const double slope_first = std::abs(t.lift_m[1] - y0) / (t.angle_deg[1] - t.angle_deg[0]);
      const double slope_last = std::abs(t.lift_m[last] - t.lift_m[last - 1]) / (t.angle_deg[last] - t.angle_deg[last - 1]);
      allowed += 2.0 * std::max(slope_first, slope_last) * (360.0 - t.angle_deg[last]);
    }
    if (std::abs(t.lift_m[last] - y0) > allowed) {
      throw_input_error(row_at(t, last) + ": field 2",
                        "a whole-cam table that closes: the lift at " + format_number(t.angle_deg[last]) +
                            " deg within " + format_readable(allowed) + " m of the lift at 0 deg, " + format_readable(y0, 10) + " m",
                        format_readable(t.lift_m[last], 10) + " m");
    }
    for (std::size_t i = 0; i < (has_360 ? last : rows); ++i) used.push_back(i);
  } else {
    if (t.angle_deg.front() > start_deg + kAngleMatchDeg || t.angle_deg.back() < end_deg - kAngleMatchDeg) {
      throw_input_error(t.source, "a table covering its segment, " + format_number(start_deg) + "-" +
                                      format_number(end_deg) + " deg (rows at both ends)",
                        "cam angles " + format_number(t.angle_deg.front()) + "-" + format_number(t.angle_deg.back()) + " deg");
    }
    for (std::size_t i = 0; i < rows; ++i) {
      if (t.angle_deg[i] >= start_deg - kAngleMatchDeg && t.angle_deg[i] <= end_deg + kAngleMatchDeg) used.push_back(i);
    }
    if (used.size() < kMinTableRows || std::abs(t.angle_deg[used.front()] - start_deg) > kAngleMatchDeg ||
        std::abs(t.angle_deg[used.back()] - end_deg) > kAngleMatchDeg) {
      throw_input_error(t.source, "at least " + std::to_string(kMinTableRows) + " rows in the segment " +
                                      format_number(start_deg) + "-" + format_number(end_deg) +
                                      " deg, one at each end",
                        std::to_string(used.size()) + " rows");
    }
    if (start_level_m && std::abs(t.lift_m[used.front()] - *start_level_m) > two_roundings(q)) {
      throw_input_error(row_at(t, used.front()) + ": field 2",
                        "the lift the program reaches at " + format_number(start_deg) + " deg, " +
                            format_readable(*start_level_m, 10) + " m (within the rounding)",
                        format_readable(t.lift_m[used.front()], 10) + " m");
    }
  }
  for (std::size_t i : used) {
    x.push_back(t.angle_deg[i] * kDegToRad);
    y.push_back(t.lift_m[i]);
    dy.push_back(summary_.dy_m);
    knot_deg_.push_back(t.angle_deg[i]);
  }
  summary_.points = x.size();
  summary_.rows = periodic ? rows : used.size();
  summary_.smoothing_per_point = periodic ? 1.0 : spline == TableSpline::quintic ? 2.0 : 4.0;
  const std::vector<double> y_table = y;
  fit_steps(y, breaks_deg, breaks_key, periodic, start_deg, end_deg, x);
  // Default SM: N for the periodic fit (the chi-square of the rounding);
  // 4 N for a rest-to-rest fit, whose ends hold the corners the periodic
  // fit would round: what is left to smooth is the rounding ripple inside,
  // which excites the follower's residual vibration (the RMS deviation
  // measured 1.04-1.36 times the closed form's at N, 1.00-1.11 at 4 N, for
  // the five C2 laws at 0.5 and 1 deg; docs/lift-tables.md). The quintic's
  // 2 N: its bias at 0.1 um is smaller there than at 4 N and its spread over
  // equally valid tables half a point either way (docs/lift-tables.md).
  const double rows_sm = static_cast<double>(x.size()) * summary_.smoothing_per_point;
  summary_.smoothing = smoothing ? *smoothing : rows_sm;
  summary_.smoothing_default = !smoothing.has_value();
  if (periodic) {
    spline_ = SmoothingSpline::fit_periodic(x, y, dy, summary_.smoothing, 2.0 * std::numbers::pi);
  } else {
    // A segment starts and ends at rest, as its neighbours do (a dwell, or a
    // law from rest to rest): the fit is the rest-to-rest spline, S = the
    // level, S' = S'' = 0 at both ends, so that it joins a dwell or another
    // law's rest with S, S', S'' continuous (docs/lift-tables.md, "Segment
    // ends"). The start is where the program is; the end is the table's.
    const double end_level = end_level_m ? *end_level_m : y.back();
    const double start_level = start_level_m ? *start_level_m : y.front();
    spline_ = spline == TableSpline::quintic
                  ? SmoothingSpline::fit_quintic_at_rest(x, y, dy, summary_.smoothing, start_level, end_level)
                  : SmoothingSpline::fit_at_rest(x, y, dy, summary_.smoothing, start_level, end_level);
  }
  double sum2 = 0.0;
  for (std::size_t k = 0; k < used.size(); ++k) {
    // Without steps the fitted value at a knot is the spline's a_k; with
    // them, the spline plus the steps' functions there.
    const double fitted = steps_.empty() ? spline_->a()[k] : at(x[k]).s;
    const double r = fitted - t.lift_m[used[k]];
    summary_.max_deviation_m = std::max(summary_.max_deviation_m, std::abs(r));
    sum2 += r * r;
  }
  summary_.rms_deviation_m = std::sqrt(sum2 / static_cast<double>(used.size()));
  report_smoothed_steps(x, y_table, periodic);
}

LiftValues TableCurve::at(double theta) const {
  const SplineValue v = spline_->at(theta);
  if (!steps_.empty()) {
    LiftValues out = spline_values(theta, v);
    for (const Step& st : steps_) {
      const LiftValues p = st.shape.at(theta);
      out.s += st.size * p.s;
      out.ds += st.size * p.ds;
      out.d2s += st.size * p.d2s;
      out.d3s += st.size * p.d3s;
    }
    return out;
  }
  return spline_values(theta, v);
}

LiftValues TableCurve::spline_values(double theta, const SplineValue& v) const {
  if (spline_->degree() != 3) return {v.s, v.ds, v.d2s, v.d3s};  // the quintic's own, from the same interval
  // d3s: 6 d_i of the interval (0 beyond the ends, where the curve is a line or at rest).
  const auto k = spline_->knots();
  double w = theta;
  if (spline_->period() > 0.0) w -= spline_->period() * std::floor((w - k.front()) / spline_->period());
  double d3 = 0.0;
  if (w >= k.front()) {
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(k.begin(), k.end(), w) - k.begin()) - 1;
    if (i + 1 < k.size()) d3 = 6.0 * spline_->d()[i];
  }
  return {v.s, v.ds, v.d2s, d3};
}

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A found step is told apart from a given one nearer than this many spacings.
constexpr double kSameStepSpacings = 3.0;
// A step the fit rounds away is reported when its estimate is this many
// standard deviations from zero and at least this share of the fitted
// curve's largest |S''| (below it, the truncation of the local cubics on a
// table written with every digit).
constexpr double kSmoothedSignificance = 4.0;
constexpr double kSmoothedRelative = 0.02;
// The quantum of a lift written with every digit: the rounding of a double.
double effective_quantum(double q, const std::vector<double>& y) {
  double big = 0.0;
  for (double v : y) big = std::max(big, std::abs(v));
  return std::max(q, 4.0 * std::numeric_limits<double>::epsilon() * big);
}
}  // namespace

void TableCurve::fit_steps(std::vector<double>& y, std::span<const double> breaks_deg, const std::string& breaks_key,
                           bool periodic, double start_deg, double end_deg, const std::vector<double>& x) {
  // Given breaks: in the fit's range, increasing.
  const double lo_deg = periodic ? 0.0 : start_deg, hi_deg = periodic ? 360.0 : end_deg;
  std::vector<double> at;  // radians
  std::vector<double> at_deg;  // as given (a found step's: from its radians)
  std::vector<bool> given;
  for (std::size_t i = 0; i < breaks_deg.size(); ++i) {
    const double b = breaks_deg[i];
    const bool inside = periodic ? (b >= 0.0 && b < 360.0) : (b >= start_deg - kAngleMatchDeg && b <= end_deg + kAngleMatchDeg);
    if (!std::isfinite(b) || !inside || (i > 0 && !(b > breaks_deg[i - 1]))) {
      throw_input_error(breaks_key + "[" + std::to_string(i + 1) + "]",
                        "a cam angle in [" + format_number(lo_deg) + (periodic ? ", 360)" : ", " + format_number(hi_deg) + "]") +
                            " deg, the fit of " + summary_.source + ", after the previous break",
                        format_number(b) + " deg");
    }
    double r = b * kDegToRad;
    if (!periodic) r = std::clamp(r, x.front(), x.back());
    at.push_back(r);
    at_deg.push_back(b);
    given.push_back(true);
  }
  const double spacing = (x.back() - x.front()) / static_cast<double>(x.size() - 1);
  const double period = periodic ? kTwoPi : 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  const double q_eff = effective_quantum(summary_.rounding_m, y);
  for (const StepCandidate& c : find_steps(x, y, q_eff, period)) {
    bool near_given = false;
    for (std::size_t i = 0; i < breaks_deg.size(); ++i) {
      double d = std::abs(c.at_rad - at[i]);
      if (periodic) d = std::min(d, kTwoPi - d);
      if (d <= kSameStepSpacings * spacing) near_given = true;
    }
    if (near_given) continue;
    const double excess = std::abs(c.sum_m);
    if (excess >= kFoundOverRounding * c.rounding_bound_m && excess >= kFoundOverSmooth * 3.0 * c.smooth_m) {
      // The centroid is off by the smooth curve's share of the spike; the
      // local fit's residual places the step to a small share of the spacing.
      at.push_back(refine_step_angle(x, y, period, c.at_rad, 0.5 * spacing, -inf, inf));
      at_deg.push_back(at.back() / kDegToRad);
      given.push_back(false);
    } else {
      unhonoured_.push_back(c);
    }
  }
  std::vector<std::size_t> order(at.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return at[a] < at[b]; });
  const std::size_t n = order.size();
  const double dy = summary_.dy_m;
  for (std::size_t k = 0; k < n; ++k) {
    const double b = at[order[k]];
    double lo = -inf, hi = inf;
    if (n > 1 || !periodic) {
      if (k > 0) lo = at[order[k - 1]];
      else if (periodic) lo = at[order[n - 1]] - kTwoPi;
      if (k + 1 < n) hi = at[order[k + 1]];
      else if (periodic) hi = at[order[0]] + kTwoPi;
    }
    int side = 0;
    if (!periodic && b <= x.front() + 1e-9 * spacing) side = 1;
    if (!periodic && b >= x.back() - 1e-9 * spacing) side = -1;
    const StepEstimate e = estimate_step(x, y, dy, period, b, side, lo, hi);
    const bool is_given = given[order[k]];
    if (!e.ok) {
      if (!is_given) continue;
      throw_input_error(breaks_key, "breaks with at least 4 table rows of " + summary_.source +
                                        " between each and the next break or the end of the fit",
                        format_number(b / kDegToRad) + " deg");
    }
    const double deg = at_deg[order[k]];
    summary_.breaks.push_back({periodic && deg >= 360.0 ? deg - 360.0 : deg, e.step, e.sd, is_given});
    steps_.push_back({periodic ? StepFunction::periodic(b, kTwoPi) : StepFunction::at_rest(b, x.front(), x.back()), e.step});
    break_rad_.push_back(b);
    break_side_.push_back(side);
  }
  if (steps_.empty()) return;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (const Step& st : steps_) y[i] -= st.size * st.shape.at(x[i]).s;
  }
}

void TableCurve::report_smoothed_steps(const std::vector<double>& x, const std::vector<double>& y, bool periodic) {
  double peak = 0.0;  // the fitted curve's largest |S''| at the knots
  for (double v : x) peak = std::max(peak, std::abs(at(v).d2s));
  const double period = periodic ? kTwoPi : 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  const auto nearest = [&](double b, double& lo, double& hi) {
    lo = -inf, hi = inf;
    for (double r : break_rad_) {
      if (r < b && r > lo) lo = r;
      if (r > b && r < hi) hi = r;
    }
  };
  const auto consider = [&](double b, int side) {
    double lo, hi;
    nearest(b, lo, hi);
    const StepEstimate e = estimate_step(x, y, summary_.dy_m, period, b, side, lo, hi);
    if (!e.ok) return;
    if (std::abs(e.step) > kSmoothedSignificance * e.sd && std::abs(e.step) >= kSmoothedRelative * peak) {
      const double deg = b / kDegToRad;
      summary_.smoothed_steps.push_back({periodic && deg >= 360.0 ? deg - 360.0 : deg, e.step, e.sd, false});
    }
  };
  if (!periodic) {
    // The ends of a rest-to-rest fit hold S'' = 0: a table that arrives with
    // an acceleration of its own steps there.
    bool start_held = false, end_held = false;
    for (int s : break_side_) start_held |= s == 1, end_held |= s == -1;
    if (!start_held) consider(x.front(), 1);
    if (!end_held) consider(x.back(), -1);
  }
  for (const StepCandidate& c : unhonoured_) consider(c.at_rad, 0);
  std::sort(summary_.smoothed_steps.begin(), summary_.smoothed_steps.end(),
            [](const TableStep& a, const TableStep& b) { return a.angle_deg < b.angle_deg; });
}

std::vector<double> TableCurve::break_angles_rad() const {
  std::vector<double> out;
  for (double b : break_rad_) out.push_back(b >= kTwoPi ? b - kTwoPi : b);
  return out;
}

std::vector<double> TableCurve::fitted_at_knots() const {
  std::vector<double> v;
  for (double deg : knot_deg_) v.push_back(spline_->at(deg * kDegToRad).s);
  return v;
}

}  // namespace coscad
