#include "reference/cam_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace coscad {
namespace {

void keep_min(std::optional<AtAngle>& slot, double value, double angle_deg) {
  if (!slot || value < slot->value) slot = AtAngle{value, angle_deg};
}
void keep_max(std::optional<AtAngle>& slot, double value, double angle_deg) {
  if (!slot || value > slot->value) slot = AtAngle{value, angle_deg};
}

std::string mm(double metres) { return format_number(std::round(metres * 1e7) / 1e4) + " mm"; }
std::string deg(double degrees) { return format_number(std::round(degrees * 100.0) / 100.0) + " deg"; }

}  // namespace

CamGeometryReport analyse_cam_geometry_exhaustive(const CamGeometry& g, const LiftProfile& lift,
                                                  const CamProgram& program, double step_deg) {
  CamGeometryReport r;
  const double to_deg = 180.0 / std::numbers::pi;
  r.base_circle_pressure_deg = 0.0 - std::asin(g.offset_m / (g.base_radius_m + g.roller_radius_m)) * to_deg;  // +0 at e = 0
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  // The surface point runs clockwise about the axis as theta grows: its
  // polar angle must fall at every step.
  const ProfilePoint start = profile_point(g, 0.0, lift.at(0.0));
  double previous_polar = std::atan2(start.y, start.x);
  for (int k = 0; k < n; ++k) {
    const double angle = k * step_deg;
    const double theta = angle / to_deg;
    const LiftValues l = lift.at(theta);
    if (k > 0 && !r.surface_doubles_back_deg) {
      const ProfilePoint p = profile_point(g, theta, l);
      const double polar = std::atan2(p.y, p.x);
      const double turn = std::remainder(polar - previous_polar, 2.0 * std::numbers::pi);
      if (turn >= 0.0) r.surface_doubles_back_deg = angle;
      previous_polar = polar;
    }
    const SegmentKind kind = program.segments()[program.segment_index(theta)].kind;
    const double phi = pressure_angle(g, l) * to_deg;
    if (kind == SegmentKind::rise) keep_max(r.rise_pressure_max_deg, phi, angle);
    if (kind == SegmentKind::return_) keep_min(r.return_pressure_min_deg, phi, angle);
    const double rho = pitch_curvature_radius(g, l);
    if (!std::isfinite(rho)) continue;
    if (rho > 0.0) {
      keep_min(r.pitch_convex_min_m, rho, angle);
      if (rho > g.roller_radius_m) keep_min(r.surface_convex_min_m, rho - g.roller_radius_m, angle);
      else r.undercut = true;
    } else {
      keep_min(r.surface_concave_min_m, g.roller_radius_m - rho, angle);
    }
  }
  r.points_evaluated = static_cast<std::size_t>(n);
  return r;
}

namespace {

// The quantities the fast scan ranks, each as a value to minimise on a
// domain (NaN outside it): the value the exhaustive scan keeps, or a
// function of the lift that orders the same way.
enum Tracked : int {
  kRisePressure,    // -(s' - e) / (y0 + s) on the rises: atan2 is increasing in the ratio
  kReturnPressure,  // (s' - e) / (y0 + s) on the returns
  kPitchConvex,     // rho where 0 < rho < inf: the exhaustive value itself
  kSurfaceConvex,   // rho - R_r where R_r < rho < inf: itself
  kSurfaceConcave,  // R_r - rho where rho < 0: itself
  kTracked
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kToDeg = 180.0 / std::numbers::pi;

// The rate of the surface point's polar angle psi about the cam axis,
// d psi / d theta, from s, s', s'' alone. The surface point is S = P - R_r n
// (P the pitch point, n its outward unit normal) and, as for any offset
// curve, S' = (1 - R_r / rho) P'; in the frame turned to theta = 0,
// P = (e, y) and P' = (y, p), so S x P' = R_r |P'| - (y^2 - e p) and
//   x S_y' - y S_x' = S x S' = (1 - R_r / rho) (R_r sqrt(y^2 + p^2) - (y^2 - e p)),
//   |S|^2 = y^2 + e^2 + R_r^2 - 2 R_r (y^2 - e p) / sqrt(y^2 + p^2),
// with y = y0 + s, p = s' - e, 1 / rho = denominator / numerator of
// pitch_point (no division by zero where the pitch curve is straight). It is
// -1 on a base circle and turns non-negative where the surface stops
// running clockwise about the axis: where the offset curve folds
// (0 < rho < R_r) or passes the axis the wrong way.
double polar_rate(const CamGeometry& g, const LiftValues& l) {
  const double y = g.y0_m + l.s;
  const double p = l.ds - g.offset_m;
  const double r2 = y * y + p * p;
  const double root = std::sqrt(r2);
  const double numerator = r2 * root;
  const double denominator = y * y + p * (2.0 * l.ds - g.offset_m) - y * l.d2s;
  const double radial = y * y - g.offset_m * p;
  const double cross = (1.0 - g.roller_radius_m * denominator / numerator) * (g.roller_radius_m * root - radial);
  const double s2 = y * y + g.offset_m * g.offset_m + g.roller_radius_m * g.roller_radius_m -
                    2.0 * g.roller_radius_m * radial / root;
  return cross / s2;
}

// Samples of one level of the scan: grid indices k (ascending, every
// `spacing` within a run; a run may reach one spacing past 0 or n for its
// neighbours, read periodically) and the tracked values there.
struct Samples {
  int spacing = 1;
  std::vector<int> k;
  std::vector<double> f[kTracked];
  std::vector<double> turn;  // -(d psi / d theta); the first level only
};

// The lowest value the cell between samples i and i + 1 (one spacing
// apart) could reach, estimated from the samples around it; NaN if neither
// end is in the domain.
//
// A smooth cell (both ends and their outer neighbours in the domain, no
// known break inside) gets the larger second difference at its two ends as
// the dip below its lower end: for a quadratic the dip is at most an eighth
// of it, for a kink (a V: a knot of a cubic spline, a jerk step of a law)
// inside the cell at most half of it. A cell with a break (a segment end, an
// acceleration step: the value may jump or start a new slope inside), a
// domain edge or a missing neighbour adds twice the largest first difference
// of it and its two neighbours: a linear run into the cell from either side
// over two cell widths. A domain that comes and goes twice within the four
// samples about the cell, or an end without neighbours, gives -infinity:
// the cell is not resolved at this spacing and is refined.
double lowest_in_cell(const Samples& s, const std::vector<double>& f, std::size_t i, bool has_break) {
  const std::size_t size = s.k.size();
  auto adjacent = [&](std::size_t a) {  // samples a and a + 1 one spacing apart
    return a + 1 < size && s.k[a + 1] - s.k[a] == s.spacing;
  };
  auto in = [](double v) { return !std::isnan(v); };
  const double a = f[i], b = f[i + 1];
  if (!in(a) && !in(b)) return kNaN;
  const bool left = i > 0 && adjacent(i - 1), right = adjacent(i + 1);
  const double l = left ? f[i - 1] : kNaN, r = right ? f[i + 2] : kNaN;
  const bool inside = in(a) && in(b);
  if (inside && in(l) && in(r) && !has_break) {
    return std::min(a, b) - std::max(std::abs(l - 2.0 * a + b), std::abs(a - 2.0 * b + r));
  }
  int flips = (in(a) != in(b)) ? 1 : 0;
  if (left) flips += in(l) != in(a);
  if (right) flips += in(b) != in(r);
  if (flips >= 2) return -std::numeric_limits<double>::infinity();
  double curvature = 0.0, slope = 0.0;
  bool known = false;
  if (in(l) && in(a) && in(b)) curvature = std::max(curvature, std::abs(l - 2.0 * a + b)), known = true;
  if (in(a) && in(b) && in(r)) curvature = std::max(curvature, std::abs(a - 2.0 * b + r)), known = true;
  if (in(l) && in(a)) slope = std::max(slope, std::abs(a - l)), known = true;
  if (inside) slope = std::max(slope, std::abs(b - a)), known = true;
  if (in(b) && in(r)) slope = std::max(slope, std::abs(r - b)), known = true;
  if (!known) return -std::numeric_limits<double>::infinity();
  const double lower_end = !in(a) ? b : (!in(b) ? a : std::min(a, b));
  return lower_end - (curvature + 2.0 * slope);
}

// Marks (in `marked`, one entry per sample: the cell from it to the next)
// the cells of one tracked quantity to refine: every cell that could hold a
// value below the level's best B (plus `slack` of it), and, so that the
// first occurrence wins as in the exhaustive scan, the two cells about the
// first sample attaining B and every earlier cell that could reach B
// itself. A later cell whose ends and estimate sit exactly at B (a dwell of
// the ideal program: one value to the bit) holds no better value.
// Samples i and i + 1 one spacing apart (NaN-free |differences| need it).
bool s_adjacent(const Samples& s, std::size_t i) { return i + 1 < s.k.size() && s.k[i + 1] - s.k[i] == s.spacing; }

// Per sample of a level: 1 if the cell from it to the next is one of the
// scan's (starts in 0 .. n - 1, the next sample one spacing on), 2 if both
// its neighbours are one spacing away (its second difference is known).
std::vector<unsigned char> sample_layout(const Samples& s, int n) {
  const std::size_t size = s.k.size();
  std::vector<unsigned char> layout(size, 0);
  for (std::size_t i = 0; i + 1 < size; ++i) {
    const bool cell = s.k[i] >= 0 && s.k[i] < n && s.k[i + 1] - s.k[i] == s.spacing;
    const bool interior = i > 0 && s.k[i] - s.k[i - 1] == s.spacing && s.k[i + 1] - s.k[i] == s.spacing;
    layout[i] = static_cast<unsigned char>((cell ? 1 : 0) | (interior ? 2 : 0));
  }
  return layout;
}

void mark_cells(const Samples& s, const std::vector<unsigned char>& layout, const std::vector<double>& f, int n,
                const std::vector<char>& breaks, const std::vector<char>& forced, double relative_slack,
                std::vector<char>& marked, std::vector<double>& second) {
  const std::size_t size = s.k.size();
  if (size < 2) return;
  double best = std::numeric_limits<double>::infinity();
  std::size_t first_best = size;
  for (std::size_t i = 0; i < size; ++i) {
    if (f[i] < best && s.k[i] >= 0 && s.k[i] < n) {  // false for NaN
      best = f[i];
      first_best = i;
    }
  }
  // |Second difference| at each sample with both neighbours one spacing
  // away; NaN elsewhere, and where any of the three is outside the domain.
  second.resize(size);
  second[0] = second[size - 1] = kNaN;
  for (std::size_t i = 1; i + 1 < size; ++i) {
    const double d = std::abs(f[i - 1] - 2.0 * f[i] + f[i + 1]);
    second[i] = (layout[i] & 2) ? d : kNaN;
  }
  if (first_best == size) {
    for (std::size_t i = 0; i + 1 < size; ++i) {
      if ((layout[i] & 1) && forced[i]) marked[i] = 1;
    }
    return;
  }
  const double threshold = best + relative_slack * std::abs(best);
  for (std::size_t i = 0; i + 1 < size; ++i) {
    if (!(layout[i] & 1) || marked[i]) continue;
    if (forced[i]) {
      marked[i] = 1;
      continue;
    }
    const double a = f[i], b = f[i + 1];
    if (std::isnan(a) && std::isnan(b)) continue;
    const double da = second[i], db = second[i + 1];
    // The smooth cell of lowest_in_cell, inline (most cells are): both
    // second differences known means all four samples are in the domain.
    const double low = !breaks[i] && !std::isnan(da + db) ? std::min(a, b) - std::max(da, db)
                                                          : lowest_in_cell(s, f, i, breaks[i] != 0);
    if (i < first_best ? low <= threshold : low < threshold) marked[i] = 1;  // false for NaN
  }
  if (first_best > 0 && (layout[first_best - 1] & 1)) marked[first_best - 1] = 1;
  if (layout[first_best] & 1) marked[first_best] = 1;
}

// The curvature 1/rho is continuous through an inflection (rho passes
// through infinity), so a concave stretch narrower than a cell, between two
// convex samples, shows as a dip of 1/rho below zero that the samples of
// R_r - rho cannot see (nor a convex one between concave samples). Marks
// every cell whose curvature could cross zero between its ends (the ends'
// range widened by the nearby second differences and twice the first
// differences) and reach a radius that would beat the level's best: a
// concave |rho| with R_r + |rho| at most the best R_r - rho, a convex rho
// at most the best rho or with rho - R_r at most the best R_c.
void mark_curvature_islands(const Samples& s, const std::vector<unsigned char>& layout, int n, double roller,
                            std::vector<char>& marked) {
  const std::size_t size = s.k.size();
  if (size < 2) return;
  const std::vector<double>& convex = s.f[kPitchConvex];
  const std::vector<double>& surface = s.f[kSurfaceConvex];
  const std::vector<double>& concave = s.f[kSurfaceConcave];
  auto best_of = [&](const std::vector<double>& f) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < size; ++i) {
      if (s.k[i] >= 0 && s.k[i] < n && f[i] < best) best = f[i];
    }
    return best;
  };
  const double best_convex = best_of(convex), best_surface = best_of(surface), best_concave = best_of(concave);
  std::vector<double> kappa(size);
  for (std::size_t i = 0; i < size; ++i) {
    kappa[i] = !std::isnan(convex[i]) ? 1.0 / convex[i] : (!std::isnan(concave[i]) ? 1.0 / (roller - concave[i]) : 0.0);
  }
  for (std::size_t i = 0; i + 1 < size; ++i) {
    if (!(layout[i] & 1) || marked[i]) continue;
    const double a = kappa[i], b = kappa[i + 1];
    const bool both_convex = a > 0.0 && b > 0.0, both_concave = a < 0.0 && b < 0.0;
    if (!both_convex && !both_concave) continue;  // a sign change: the domain-edge rules hold there
    double spread = std::abs(b - a);
    if (i > 0 && s_adjacent(s, i - 1)) spread = std::max(spread, std::abs(a - kappa[i - 1]));
    if (s_adjacent(s, i + 1)) spread = std::max(spread, std::abs(kappa[i + 2] - b));
    double curvature = 0.0;
    if (layout[i] & 2) curvature = std::max(curvature, std::abs(kappa[i - 1] - 2.0 * a + b));
    if (layout[i + 1] & 2) curvature = std::max(curvature, std::abs(a - 2.0 * b + kappa[i + 2]));
    const double bound = curvature + 2.0 * spread;
    if (both_convex) {
      const double lowest = std::min(a, b) - bound;
      if (lowest < 0.0 && roller - 1.0 / lowest <= best_concave) marked[i] = 1;
    } else {
      const double highest = std::max(a, b) + bound;
      if (highest > 0.0 && (1.0 / highest <= best_convex || 1.0 / highest - roller <= best_surface)) marked[i] = 1;
    }
  }
}

}  // namespace

// How it works and why it finds the exhaustive scan's points: the comments
// on lowest_in_cell and mark_cells, and docs/geometry.md, "How the scan
// works".
CamGeometryReport analyse_cam_geometry(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                       double step_deg) {
  const double to_deg = kToDeg;
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  // The spacings of the levels, in grid points: kGeometryCoarseStepDeg, then
  // a tenth of it where that divides, then every grid point. The coarse
  // spacing divides n.
  // The ideal program of the laws alone (no lift table, no lift error) is
  // smooth between its known breaks at every scale: the wider step.
  const CamProgram* ideal = dynamic_cast<const CamProgram*>(&lift);
  bool laws_only = ideal != nullptr;
  if (ideal) {
    for (const Segment& s : ideal->segments()) laws_only = laws_only && !s.table;
  }
  int m = static_cast<int>(std::lround((laws_only ? kGeometryCoarseStepLawsDeg : kGeometryCoarseStepDeg) / step_deg));
  while (m >= 3 && n % m != 0) --m;
  if (m < 3 || n / m < 8) return analyse_cam_geometry_exhaustive(g, lift, program, step_deg);
  std::vector<int> spacings{m};
  for (int sub : {10, 5, 2}) {
    if (m % sub == 0 && m / sub > 1) {
      spacings.push_back(m / sub);
      break;
    }
  }
  spacings.push_back(1);

  CamGeometryReport r;
  r.base_circle_pressure_deg = 0.0 - std::asin(g.offset_m / (g.base_radius_m + g.roller_radius_m)) * to_deg;
  const std::vector<Segment>& segments = program.segments();
  auto wrapped = [n](int k) { return ((k % n) + n) % n; };
  auto theta_of = [&](int k) { return (wrapped(k) * step_deg) / to_deg; };  // as the exhaustive scan's

  // Known breaks, in grid points: segment ends and the lift's acceleration
  // steps; and the strokes, for the narrow-stroke rule.
  std::vector<double> break_at;
  for (const Segment& s : segments) break_at.push_back(s.start_rad * to_deg / step_deg);
  for (double theta : lift.acceleration_discontinuities()) break_at.push_back(wrap_angle(theta) * to_deg / step_deg);

  // Evaluates the samples' values (the turn rate too on the first level).
  auto evaluate = [&](Samples& s, bool with_turn) {
    const std::size_t size = s.k.size();
    for (auto& v : s.f) v.assign(size, kNaN);
    if (with_turn) s.turn.assign(size, kNaN);
    for (std::size_t i = 0; i < size; ++i) {
      const double theta = theta_of(s.k[i]);
      const LiftValues l = lift.at(theta);
      ++r.points_evaluated;
      const SegmentKind kind = segments[program.segment_index(theta)].kind;
      const PitchPoint pp = pitch_point(g, l);
      if (kind == SegmentKind::rise) s.f[kRisePressure][i] = -(pp.p / pp.y);
      if (kind == SegmentKind::return_) s.f[kReturnPressure][i] = pp.p / pp.y;
      const double rho = pp.radius;
      if (std::isfinite(rho)) {
        if (rho > 0.0) {
          s.f[kPitchConvex][i] = rho;
          if (rho > g.roller_radius_m) s.f[kSurfaceConvex][i] = rho - g.roller_radius_m;
        } else {
          s.f[kSurfaceConcave][i] = g.roller_radius_m - rho;
        }
      }
      if (with_turn) s.turn[i] = -polar_rate(g, l);
    }
  };
  // Per cell (sample i to i + 1): a known break inside or at an end; a
  // stroke narrower than three cells overlapping it (its pressure angle may
  // hide between samples: refined whole).
  auto cell_flags = [&](const Samples& s, std::vector<char>& breaks, std::vector<char>& narrow_rise,
                        std::vector<char>& narrow_return) {
    const std::size_t size = s.k.size();
    breaks.assign(size, 0);
    narrow_rise.assign(size, 0);
    narrow_return.assign(size, 0);
    if (size < 2) return;
    const double width = s.spacing;
    // The cells from the first whose end reaches `from` to the last whose
    // start is at most `to`.
    auto flag = [&](double from, double to, std::vector<char>& flags) {
      std::size_t i = static_cast<std::size_t>(
          std::lower_bound(s.k.begin(), s.k.end(), from, [](int k, double x) { return k < x; }) - s.k.begin());
      i = i > 0 ? i - 1 : 0;
      for (; i + 1 < size && s.k[i] <= to; ++i) {
        if (s.k[i + 1] >= from) flags[i] = 1;
      }
    };
    for (double x : break_at) {
      for (double shifted : {x - n, x, x + n}) flag(shifted - 1e-6, shifted + 1e-6, breaks);
    }
    for (const Segment& seg : segments) {
      if (seg.kind == SegmentKind::dwell) continue;
      const double start = seg.start_rad * to_deg / step_deg, end = seg.end_rad * to_deg / step_deg;
      if (end - start >= 3.0 * width) continue;
      for (double shift : {-static_cast<double>(n), 0.0, static_cast<double>(n)}) {
        flag(start + shift - width, end + shift + width, seg.kind == SegmentKind::rise ? narrow_rise : narrow_return);
      }
    }
  };

  // The first level: every m-th grid point round the cam, one spacing past
  // each end for the neighbours.
  Samples level;
  level.spacing = m;
  for (int k = -m; k <= n + m; k += m) level.k.push_back(k);
  {
    // Evaluate 0 .. n - m once; the three points past the ends are copies.
    Samples core;
    core.spacing = m;
    for (int k = 0; k < n; k += m) core.k.push_back(k);
    evaluate(core, true);
    const std::size_t count = core.k.size();
    auto copy = [&](const std::vector<double>& from, std::vector<double>& to) {
      to.resize(count + 3);
      to[0] = from[count - 1];
      for (std::size_t i = 0; i < count; ++i) to[i + 1] = from[i];
      to[count + 1] = from[0];
      to[count + 2] = from[1];
    };
    for (int q = 0; q < kTracked; ++q) copy(core.f[q], level.f[q]);
    copy(core.turn, level.turn);
  }

  // The polar angle's cells: where d psi / d theta could come within 1e-6
  // of zero (about -1 on a cam that is star-shaped about its axis).
  std::vector<char> turn_cells(level.k.size(), 0);
  std::vector<char> breaks, narrow_rise, narrow_return, none;
  std::vector<double> scratch;
  cell_flags(level, breaks, narrow_rise, narrow_return);
  for (std::size_t i = 0; i + 1 < level.k.size(); ++i) {
    if (level.k[i] < 0 || level.k[i] >= n) continue;
    const double low = lowest_in_cell(level, level.turn, i, breaks[i] != 0);
    if (!(low > 1e-6)) turn_cells[i] = 1;
  }
  const Samples first_level = level;

  // Each level: mark the cells that could hold a better value, sample them
  // at the next spacing (one more sample past each end), down to every grid
  // point. The pressure angles are ranked on the ratio: two grid points
  // whose ratios are a few units in the last place apart may rank the other
  // way in atan2, so their cells are kept within 1e-12.
  std::vector<int> exact;            // ascending grid points
  std::vector<char> exact_pressure;  // each: in a cell marked for a pressure angle
  for (std::size_t li = 1; li < spacings.size(); ++li) {
    if (li > 1) cell_flags(level, breaks, narrow_rise, narrow_return);
    none.assign(level.k.size(), 0);
    const std::vector<unsigned char> layout = sample_layout(level, n);
    std::vector<char> pressure(level.k.size(), 0), radius(level.k.size(), 0);
    mark_cells(level, layout, level.f[kRisePressure], n, breaks, narrow_rise, 1e-12, pressure, scratch);
    mark_cells(level, layout, level.f[kReturnPressure], n, breaks, narrow_return, 1e-12, pressure, scratch);
    mark_cells(level, layout, level.f[kPitchConvex], n, breaks, none, 0.0, radius, scratch);
    // rho - R_r runs down to 0 where rho crosses R_r: a cell with the
    // crossing (both ends convex, one undercut) could hold any small value
    // and is marked; so is one with both ends undercut where rho could rise
    // past R_r in between (its ends plus twice the nearby first differences).
    std::vector<char>& crossing = none;
    {
      const std::vector<double>& pitch = level.f[kPitchConvex];
      const std::vector<double>& surface = level.f[kSurfaceConvex];
      for (std::size_t i = 0; i + 1 < level.k.size(); ++i) {
        if (!(layout[i] & 1) || std::isnan(pitch[i]) || std::isnan(pitch[i + 1])) continue;
        const bool a_in = !std::isnan(surface[i]), b_in = !std::isnan(surface[i + 1]);
        if (a_in != b_in) {
          crossing[i] = 1;
        } else if (!a_in) {
          double slope = std::abs(pitch[i + 1] - pitch[i]);
          if (i > 0 && s_adjacent(level, i - 1)) slope = std::max(slope, std::abs(pitch[i] - pitch[i - 1]));
          if (i + 2 < level.k.size() && s_adjacent(level, i + 1)) {
            slope = std::max(slope, std::abs(pitch[i + 2] - pitch[i + 1]));
          }
          if (!(std::max(pitch[i], pitch[i + 1]) + 2.0 * slope < g.roller_radius_m)) crossing[i] = 1;
        }
      }
    }
    mark_cells(level, layout, level.f[kSurfaceConvex], n, breaks, crossing, 0.0, radius, scratch);
    std::fill(none.begin(), none.end(), 0);
    mark_cells(level, layout, level.f[kSurfaceConcave], n, breaks, none, 0.0, radius, scratch);
    mark_curvature_islands(level, layout, n, g.roller_radius_m, radius);
    // The marked cells come in ascending order and each run of samples
    // ascends: appending only what lies past the last sample keeps the
    // next level sorted and unique.
    const int next = spacings[li];
    if (next == 1) {
      for (std::size_t i = 0; i < level.k.size(); ++i) {
        if (!pressure[i] && !radius[i]) continue;
        for (int k = std::max(level.k[i], 0); k <= level.k[i + 1] && k < n; ++k) {
          if (!exact.empty() && k <= exact.back()) {
            if (k == exact.back() && pressure[i]) exact_pressure.back() = 1;
            continue;
          }
          exact.push_back(k);
          exact_pressure.push_back(pressure[i]);
        }
      }
      break;
    }
    Samples finer;
    finer.spacing = next;
    for (std::size_t i = 0; i < level.k.size(); ++i) {
      if (!pressure[i] && !radius[i]) continue;
      for (int k = level.k[i] - next; k <= level.k[i + 1] + next; k += next) {
        if (finer.k.empty() || k > finer.k.back()) finer.k.push_back(k);
      }
    }
    evaluate(finer, false);
    level = std::move(finer);
  }

  // Every grid point of the last marked cells, in the exhaustive scan's
  // order, with its expressions and keep_min / keep_max.
  for (std::size_t e = 0; e < exact.size(); ++e) {
    const int k = exact[e];
    const bool with_pressure = exact_pressure[e] != 0;
    const double angle = k * step_deg;
    const double theta = angle / to_deg;
    const LiftValues l = lift.at(theta);
    ++r.points_evaluated;
    if (with_pressure) {
      const SegmentKind kind = segments[program.segment_index(theta)].kind;
      const double phi = pressure_angle(g, l) * to_deg;
      if (kind == SegmentKind::rise) keep_max(r.rise_pressure_max_deg, phi, angle);
      if (kind == SegmentKind::return_) keep_min(r.return_pressure_min_deg, phi, angle);
    }
    const double rho = pitch_curvature_radius(g, l);
    if (!std::isfinite(rho)) continue;
    if (rho > 0.0) {
      keep_min(r.pitch_convex_min_m, rho, angle);
      if (rho > g.roller_radius_m) keep_min(r.surface_convex_min_m, rho - g.roller_radius_m, angle);
    } else {
      keep_min(r.surface_concave_min_m, g.roller_radius_m - rho, angle);
    }
  }
  // 0 < rho <= R_r somewhere exactly when the smallest positive rho is.
  r.undercut = r.pitch_convex_min_m && !(r.pitch_convex_min_m->value > g.roller_radius_m);

  // The polar angle in the marked cells, in order, up to the first step
  // that does not fall (k > 0; the step into k compares with k - 1).
  for (std::size_t i = 0; i + 1 < first_level.k.size() && !r.surface_doubles_back_deg; ++i) {
    if (!turn_cells[i]) continue;
    auto polar_at = [&](int k) {
      const double theta = (k * step_deg) / to_deg;
      const ProfilePoint p = profile_point(g, theta, lift.at(theta));
      ++r.points_evaluated;
      return std::atan2(p.y, p.x);
    };
    const int start = first_level.k[i];
    double previous_polar = polar_at(start);
    const int end = std::min(first_level.k[i + 1], n - 1);
    for (int k = start + 1; k <= end; ++k) {
      const double polar = polar_at(k);
      const double turn = std::remainder(polar - previous_polar, 2.0 * std::numbers::pi);
      if (turn >= 0.0) {
        r.surface_doubles_back_deg = k * step_deg;
        break;
      }
      previous_polar = polar;
    }
  }
  return r;
}

std::string undercut_message(const CamGeometry& g, const CamGeometryReport& r) {
  if (!r.undercut) {
    return "the cam surface doubles back around the cam axis at cam angle " + deg(*r.surface_doubles_back_deg) +
           " (base circle radius " + mm(g.base_radius_m) + ", roller radius " + mm(g.roller_radius_m) +
           "): no cam of this lift can be cut about its axis; use a larger base circle "
           "(cam.base_circle_diameter_m) or a smaller roller (cam.roller_diameter_m)";
  }
  return "the cam profile is undercut: at cam angle " + deg(r.pitch_convex_min_m->cam_angle_deg) +
         " the pitch curve's radius of curvature is " + mm(r.pitch_convex_min_m->value) + ", under the roller radius " +
         mm(g.roller_radius_m) + ", so the roller cannot follow the surface; use a larger base circle "
         "(cam.base_circle_diameter_m) or a smaller roller (cam.roller_diameter_m)";
}

std::vector<std::string> pressure_angle_warnings(const CamGeometryReport& r, double limit_deg) {
  std::vector<std::string> out;
  auto check = [&](const std::optional<AtAngle>& a, const char* stroke) {
    if (a && std::abs(a->value) > limit_deg) {
      out.push_back("the pressure angle on the " + std::string(stroke) + " reaches " + deg(a->value) +
                    " at cam angle " + deg(a->cam_angle_deg) + ", beyond cam.pressure_angle_limit_deg = " +
                    format_number(limit_deg) + " deg (a larger base circle or an offset lowers it)");
    }
  };
  check(r.rise_pressure_max_deg, "rise");
  check(r.return_pressure_min_deg, "return");
  return out;
}

ProfileRow profile_row(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program, double angle_deg) {
  const double theta = angle_deg * std::numbers::pi / 180.0;
  const LiftValues l = lift.at(theta);
  const double y = g.y0_m + l.s;
  const double st = std::sin(theta), ct = std::cos(theta);
  const ProfilePoint surface = profile_point(g, theta, l);
  const double rho = pitch_curvature_radius(g, l);
  return {angle_deg, program.segment_index(theta), y * st + g.offset_m * ct, y * ct - g.offset_m * st,
          surface.x, surface.y, rho, rho - g.roller_radius_m, pressure_angle(g, l) * 180.0 / std::numbers::pi};
}

std::vector<ProfileRow> cam_profile(const CamGeometry& g, const LiftProfile& lift, const CamProgram& program,
                                    double step_deg) {
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  std::vector<ProfileRow> rows;
  rows.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) rows.push_back(profile_row(g, lift, program, k * step_deg));
  return rows;
}

}  // namespace coscad
