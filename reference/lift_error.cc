#include "reference/lift_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include <boost/math/tools/minima.hpp>

#include "reference/input_error.h"

namespace coscad {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double max_pressure_angle(const CamProgram& shape, const CamGeometry& g) {
  double phi_max = 0.0;
  const int n = 3600;  // 0.1 degree: within 1e-6 of the continuous maximum (a smooth peak)
  for (int k = 0; k < n; ++k) {
    phi_max = std::max(phi_max, std::abs(pressure_angle(g, shape.at(kTwoPi * k / n))));
  }
  return phi_max;
}
}  // namespace

namespace {

// The draw-independent part of simulate_lift_error: knots, mean, sigma
// (error_m holds the mean).
DiscreteLiftError error_mean(const CamProgram& shape, const CamGeometry& g, const LiftErrorSpec& spec) {
  const int n = static_cast<int>(std::lround(360.0 / spec.interval_deg));
  const double phi_max = max_pressure_angle(shape, g);
  DiscreteLiftError e;
  for (int k = 0; k < n; ++k) {
    const double theta = kTwoPi * k / n;
    const bool dwell = shape.segments()[shape.segment_index(theta)].kind == SegmentKind::dwell;
    const double sigma = dwell ? spec.waviness_sd_dwell_m : spec.waviness_sd_m;
    const double mean = phi_max > 0.0 ? spec.size_tolerance_m * pressure_angle(g, shape.at(theta)) / phi_max : 0.0;
    e.angle_rad.push_back(theta);
    e.error_m.push_back(mean);
    e.sd_m.push_back(sigma);
  }
  return e;
}

// The waviness drawn over the mean, in knot order, and the point at 2 pi.
DiscreteLiftError draw_over(DiscreteLiftError e, std::uint64_t seed, NormalGenerator generator) {
  NormalSource normal(seed, generator);
  for (std::size_t k = 0; k < e.error_m.size(); ++k) e.error_m[k] = e.error_m[k] + normal.truncated(e.sd_m[k]);
  e.angle_rad.push_back(kTwoPi);
  e.error_m.push_back(e.error_m.front());
  e.sd_m.push_back(e.sd_m.front());
  return e;
}

}  // namespace

DiscreteLiftError simulate_lift_error(const CamProgram& shape, const CamGeometry& g, const LiftErrorSpec& spec) {
  return draw_over(error_mean(shape, g, spec), spec.seed, spec.generator);
}

SplineLift::SplineLift(SmoothingSpline spline, std::shared_ptr<const CamProgram> added_ideal)
    : spline_(std::move(spline)), ideal_(std::move(added_ideal)) {}

LiftValues SplineLift::at(double theta) const {
  const double w = wrap_angle(theta);
  const SplineValue v = spline_.at(w);
  LiftValues l{v.s, v.ds, v.d2s, 0.0};
  if (ideal_) {
    const LiftValues i = ideal_->at(w);
    l.s += i.s;
    l.ds += i.ds;
    l.d2s += i.d2s;
  }
  return l;
}

std::vector<double> SplineLift::acceleration_discontinuities() const {
  // The spline is C2; an added ideal program brings its own steps.
  return ideal_ ? ideal_->acceleration_discontinuities() : std::vector<double>{};
}

double max_abs_slope(const SmoothingSpline& s) {
  const auto x = s.knots();
  const auto b = s.b(), c = s.c(), d = s.d();
  double m = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i];
    auto slope = [&](double t) { return std::abs(b[i] + t * (2.0 * c[i] + 3.0 * d[i] * t)); };
    m = std::max({m, slope(0.0), slope(h)});
    if (d[i] != 0.0) {
      const double t = -c[i] / (3.0 * d[i]);  // vertex of the quadratic S'
      if (t > 0.0 && t < h) m = std::max(m, slope(t));
    }
  }
  return m;
}

namespace {

constexpr int kSlopeSamples = 32;  // per knot interval

// The sample points of max_abs_slope_difference over knots x.
std::vector<double> slope_sample_points(std::span<const double> x) {
  std::vector<double> t;
  t.reserve((x.size() - 1) * kSlopeSamples + 1);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i];
    for (int j = 0; j < kSlopeSamples; ++j) t.push_back(x[i] + h * j / kSlopeSamples);
  }
  t.push_back(x.back());
  return t;
}

// `ideal_slope`: s' at the sample points, or empty to evaluate it here.
double max_abs_slope_difference(const SmoothingSpline& s, const LiftProfile& ideal,
                                const std::vector<double>& ideal_slope) {
  const auto f = [&](double t) { return std::abs(s.at(t).ds - ideal.at(t).ds); };
  constexpr double kCandidate = 0.99;   // refine every sample within 1 % of the largest
  // Brent's search to sqrt(eps) in the angle, as far as a maximum can be
  // located: the value is then exact to rounding (the error is quadratic).
  constexpr int kBrentBits = std::numeric_limits<double>::digits / 2;
  const std::vector<double> points = slope_sample_points(s.knots());
  std::vector<std::pair<double, double>> samples;  // (t, f(t))
  samples.reserve(points.size());
  double best = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double t = points[k];
    const double ds = ideal_slope.empty() ? ideal.at(t).ds : ideal_slope[k];
    samples.emplace_back(t, std::abs(s.at(t).ds - ds));
    best = std::max(best, samples.back().second);
  }
  const double threshold = kCandidate * best;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].second < threshold) continue;
    // The bracket: the neighbouring samples (a maximum between samples lies
    // within one sample spacing of the largest sample next to it).
    const double a = samples[k > 0 ? k - 1 : k].first;
    const double b = samples[k + 1 < samples.size() ? k + 1 : k].first;
    if (!(b > a)) continue;
    const auto peak = boost::math::tools::brent_find_minima([&](double t) { return -f(t); }, a, b, kBrentBits);
    best = std::max(best, -peak.second);
  }
  return best;
}

}  // namespace

double max_abs_slope_difference(const SmoothingSpline& s, const LiftProfile& ideal) {
  return max_abs_slope_difference(s, ideal, {});
}

namespace {
constexpr double kMmPerDegPerMPerRad = 1000.0 * std::numbers::pi / 180.0;
}  // namespace

MachinedLift simulated_machined_lift(std::shared_ptr<const CamProgram> ideal,
                                     std::shared_ptr<const CamProgram> reference, const DiscreteLiftError& e,
                                     double smoothing) {
  const auto spline_of = [&](const CamProgram& program) {
    std::vector<double> lift(e.error_m.size());
    for (std::size_t k = 0; k < lift.size(); ++k) lift[k] = program.at(e.angle_rad[k]).s + e.error_m[k];
    return SmoothingSpline::fit(e.angle_rad, lift, e.sd_m, smoothing);
  };
  SmoothingSpline whole = spline_of(*ideal);
  const double rate = reference == ideal ? max_abs_slope_difference(whole, *ideal)
                                         : max_abs_slope_difference(spline_of(*reference), *reference);
  return {std::make_shared<SplineLift>(std::move(whole), nullptr), e, rate * kMmPerDegPerMPerRad};
}

SimulatedLiftErrorPlan::SimulatedLiftErrorPlan(std::shared_ptr<const CamProgram> ideal,
                                               std::shared_ptr<const CamProgram> shape, const CamGeometry& geometry,
                                               const LiftErrorSpec& spec)
    : ideal_(std::move(ideal)), shape_(std::move(shape)), mean_(error_mean(*shape_, geometry, spec)) {
  // The knots as draw() returns them: with the point at 2 pi.
  std::vector<double> knots = mean_.angle_rad;
  knots.push_back(kTwoPi);
  for (double theta : knots) {
    ideal_lift_.push_back(ideal_->at(theta).s);
    shape_lift_.push_back(shape_->at(theta).s);
  }
  for (double t : slope_sample_points(knots)) shape_slope_.push_back(shape_->at(t).ds);
}

DiscreteLiftError SimulatedLiftErrorPlan::draw(std::uint64_t seed, NormalGenerator generator) const {
  return draw_over(mean_, seed, generator);
}

MachinedLift SimulatedLiftErrorPlan::machine(const DiscreteLiftError& e, double smoothing) const {
  const auto spline_of = [&](const std::vector<double>& s) {
    std::vector<double> lift(e.error_m.size());
    for (std::size_t k = 0; k < lift.size(); ++k) lift[k] = s[k] + e.error_m[k];
    return SmoothingSpline::fit(e.angle_rad, lift, e.sd_m, smoothing);
  };
  SmoothingSpline whole = spline_of(ideal_lift_);
  const double rate = shape_ == ideal_ ? max_abs_slope_difference(whole, *ideal_, shape_slope_)
                                       : max_abs_slope_difference(spline_of(shape_lift_), *shape_, shape_slope_);
  return {std::make_shared<SplineLift>(std::move(whole), nullptr), e, rate * kMmPerDegPerMPerRad};
}

MachinedLift inspection_machined_lift(std::shared_ptr<const CamProgram> ideal, const DiscreteLiftError& e,
                                      double smoothing) {
  SmoothingSpline alone = SmoothingSpline::fit(e.angle_rad, e.error_m, e.sd_m, smoothing);
  const double rate = max_abs_slope(alone) * kMmPerDegPerMPerRad;
  return {std::make_shared<SplineLift>(std::move(alone), std::move(ideal)), e, rate};
}

InspectionStatistics inspection_statistics(const std::vector<double>& angle,
                                           const std::vector<std::vector<double>>& x) {
  if (x.size() < 2) {
    throw_input_error("lift_error.file", "at least 2 measured realisations (error columns) for mean and variance",
                      std::to_string(x.size()));
  }
  InspectionStatistics s{angle, std::vector<double>(angle.size()), std::vector<double>(angle.size())};
  const double n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < angle.size(); ++k) {
    double sum = 0.0;
    for (const auto& r : x) sum += r[k];
    const double mean = sum / n;  // (4.21)
    double sq = 0.0;
    for (const auto& r : x) sq += (r[k] - mean) * (r[k] - mean);
    s.mean_m[k] = mean;
    s.variance_m2[k] = sq / (n - 1.0);  // (4.22)
  }
  return s;
}

DiscreteLiftError draw_realisation(const InspectionStatistics& s, std::uint64_t seed, NormalGenerator generator,
                                   double sd_for_spline_m) {
  NormalSource normal(seed, generator);
  DiscreteLiftError e;
  const std::size_t n = s.angle_rad.size();
  // A table closed at 360 degrees repeats its 0-degree draw there.
  const bool closed = n > 1 && s.angle_rad.front() == 0.0 && s.angle_rad.back() == kTwoPi;
  for (std::size_t k = 0; k < n; ++k) {
    e.angle_rad.push_back(s.angle_rad[k]);
    e.error_m.push_back(closed && k + 1 == n ? e.error_m.front()
                                             : s.mean_m[k] + normal.truncated(std::sqrt(s.variance_m2[k])));
    e.sd_m.push_back(sd_for_spline_m);
  }
  return e;
}

}  // namespace coscad
