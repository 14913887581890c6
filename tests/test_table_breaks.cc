// Corners in lift tables (docs/lift-tables.md, "Corners"): the arc cam of the
// Siconos CamFollower example as a full-digit table, its acceleration steps
// found and honoured by the fit; smooth rounded tables find none.
#include <catch2/catch.hpp>

#include "tests/valve_cam_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "reference/cam_follower_system.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/lift_table.h"
#include "reference/smoothing_spline.h"
#include "reference/table_breaks.h"

using namespace coscad;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The arc cam (docs/lift-tables.md, "The arc cam"): a knife-edge follower on
// a cam of circular arcs. An arc of radius rho whose centre is at distance k
// from the cam's axis, at angle psi from the follower's line, puts the
// follower at h(psi) = k cos psi + sqrt(rho^2 - k^2 sin^2 psi) (the slider
// crank), differentiated below in closed form.
struct ArcCam {
  static constexpr double base = 0.40;                      // base circle radius (m)
  static constexpr double k1 = 0.45, rho1 = 0.85;           // flank arc
  static constexpr double k2 = 0.40393320723821, rho3 = 0.15;  // nose arc
  static constexpr double flank_end = 1.050328174371336;    // rad after the dwell's end at 90 deg
  static constexpr double nose_end = 1.22173047639603;      // rad after 90 deg (160 deg)
  static constexpr double mass_kg = 1.221, spring_N_per_m = 1430.8;
  static constexpr double follower_at_base_m = 0.1;          // base - 0.3: the spring acts from x = 0

  static LiftValues arc(double k, double rho, double psi) {
    const double s = std::sin(psi), c = std::cos(psi);
    const double r = std::sqrt(rho * rho - k * k * s * s);
    return {k * c + r, -k * s - k * k * s * c / r,
            -k * c - k * k * std::cos(2.0 * psi) / r - k * k * k * k * s * s * c * c / (r * r * r), 0.0};
  }
  // Lift from the base circle and its derivatives at cam angle beta (rad),
  // symmetric about 180 deg; a joint belongs to the piece before it.
  static LiftValues at(double beta) {
    double sign = 1.0;
    if (beta > kPi) beta = 2.0 * kPi - beta, sign = -1.0;
    LiftValues v;
    if (beta <= kPi / 2) return {};
    if (beta <= kPi / 2 + flank_end) v = arc(k1, rho1, beta + kPi / 2);
    else if (beta <= kPi / 2 + nose_end) v = arc(k2, rho3, beta + kPi / 9 + kPi);
    else return {k2 + rho3 - base, 0.0, 0.0, 0.0};
    return {v.s - base, sign * v.ds, v.d2s, 0.0};
  }
  // Rigid separation (docs/lift-tables.md): contact holds while
  // k (x_b + s) + m w^2 s'' >= 0; on the nose arc s'' < 0 and the ratio
  // k (x_b + s) / (m (-s'')) is least at the flank-nose joint, just after the
  // step, so w_sep^2 = k (x_b + s(beta_j)) / (m (-s''(beta_j+))).
  static double separation_speed() {
    const double bj = kPi / 2 + flank_end;
    const LiftValues nose = arc(k2, rho3, bj + kPi / 9 + kPi);
    return std::sqrt(spring_N_per_m * (follower_at_base_m + nose.s - base) / (mass_kg * -nose.d2s));
  }
};

LiftTable arc_cam_table(double pitch_deg) {
  LiftTable t;
  t.source = "arc cam table";
  const int n = static_cast<int>(std::lround(360.0 / pitch_deg));
  for (int k = 0; k <= n; ++k) {
    const double deg = 360.0 * k / n;
    t.angle_deg.push_back(deg);
    t.lift_m.push_back(ArcCam::at(deg * kDeg).s);
    t.line.push_back(k + 2);
  }
  t.detected_rounding_m = 1e-17;  // every digit: "%.17g" of lifts below 1
  return t;
}

// The rigid separation speed of a curve: the least w with
// k (x_b + s) + m w^2 s'' = 0, over a fine grid with each interval's
// minimum refined (S'' is linear in each interval of the fit).
template <class Curve>
double separation_speed(const Curve& c, double step_deg) {
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  for (int k = 0; k < n; ++k) {
    const LiftValues v = c.at(2.0 * kPi * k / n);
    if (v.d2s < 0.0) {
      best = std::min(best, ArcCam::spring_N_per_m * (ArcCam::follower_at_base_m + v.s) / (ArcCam::mass_kg * -v.d2s));
    }
  }
  return std::sqrt(best);
}

struct ExactArcCam {
  LiftValues at(double theta) const { return ArcCam::at(theta); }
};

LiftTable tabulate(const CamProgram& program, double step_deg, double q) {
  LiftTable t;
  t.source = "tabulated";
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  for (int k = 0; k < n; ++k) {
    const double deg = k * step_deg;
    t.angle_deg.push_back(deg);
    t.lift_m.push_back(q > 0.0 ? std::round(program.at(deg * kDeg).s / q) * q : program.at(deg * kDeg).s);
    t.line.push_back(k + 2);
  }
  t.detected_rounding_m = q > 0.0 ? q : 1e-17;
  return t;
}
}  // namespace

TEST_CASE("the arc cam's closed form: lift and slope continuous at the joints, the steps as derived", "[table][breaks]") {
  // Independent check of the derivatives: central differences of the lift.
  constexpr double kFdStep = 1e-5;     // rad; error ~ h^2 s''' ~ 1e-10
  constexpr double kFdAtol = 1e-7;     // m/rad and m/rad^2: rounding 1e-16/h^2 ~ 1e-6 for s''... see below
  for (double deg : {100.0, 130.0, 155.0, 158.0, 205.0, 240.0}) {
    const double b = deg * kDeg;
    const LiftValues v = ArcCam::at(b);
    const double fd1 = (ArcCam::at(b + kFdStep).s - ArcCam::at(b - kFdStep).s) / (2 * kFdStep);
    const double fd2 = (ArcCam::at(b + kFdStep).ds - ArcCam::at(b - kFdStep).ds) / (2 * kFdStep);
    CHECK(std::abs(fd1 - v.ds) <= kFdAtol);
    CHECK(std::abs(fd2 - v.d2s) <= kFdAtol);
  }
  const double bj = kPi / 2 + ArcCam::flank_end;
  const LiftValues before = ArcCam::arc(ArcCam::k1, ArcCam::rho1, bj + kPi / 2);
  const LiftValues after = ArcCam::arc(ArcCam::k2, ArcCam::rho3, bj + kPi / 9 + kPi);
  constexpr double kJointAtol = 1e-9;  // the example's constants are given to 14 digits
  CHECK(std::abs(before.s - after.s) <= kJointAtol);
  CHECK(std::abs(before.ds - after.ds) <= kJointAtol);
  // The steps: k1 - k1^2/rho1 at the dwell's end (psi = pi), and -(k2 + k2^2/rho3) at the nose.
  CHECK(ArcCam::at(kPi / 2 + 1e-12).d2s == Approx(ArcCam::k1 - ArcCam::k1 * ArcCam::k1 / ArcCam::rho1).epsilon(1e-9));
  CHECK(ArcCam::at(kPi / 2 + ArcCam::nose_end - 1e-12).d2s ==
        Approx(-(ArcCam::k2 + ArcCam::k2 * ArcCam::k2 / ArcCam::rho3)).epsilon(1e-9));
  // The closed-form separation speed against a search over the exact curve.
  const double w = ArcCam::separation_speed();
  // The grid's first point after the joint is up to 1e-4 deg late: 1e-5 relative.
  CHECK(separation_speed(ExactArcCam{}, 1e-4) == Approx(w).epsilon(1e-5));
}

TEST_CASE("the arc cam table: its six steps are found and the fitted curve keeps the separation speed", "[table][breaks]") {
  const double w_exact = ArcCam::separation_speed();
  const double joint = 90.0 + ArcCam::flank_end / kDeg;
  const double joints[6] = {90.0, joint, 90.0 + ArcCam::nose_end / kDeg, 270.0 - ArcCam::nose_end / kDeg,
                            360.0 - joint, 270.0};
  for (double pitch : {0.1, 0.05, 0.01}) {
    CAPTURE(pitch);
    const LiftTable t = arc_cam_table(pitch);
    const TableCurve c(t, true, 0.0, 360.0, std::nullopt, std::nullopt, std::nullopt);
    const TableFitSummary& s = c.summary();
    CHECK(s.rows == t.angle_deg.size());
    CHECK(s.points == t.angle_deg.size() - 1);
    REQUIRE(s.breaks.size() == 6);
    for (int i = 0; i < 6; ++i) {
      CAPTURE(i);
      CHECK_FALSE(s.breaks[i].given);
      // Found to a small share of the pitch (the spike's centroid).
      constexpr double kAngleShare = 0.05;
      CHECK(std::abs(s.breaks[i].angle_deg - joints[i]) <= kAngleShare * pitch);
      const double exact = ArcCam::at(joints[i] * kDeg + 1e-9).d2s - ArcCam::at(joints[i] * kDeg - 1e-9).d2s;
      constexpr double kStepRel = 2e-3;  // the local cubics' truncation over 8 rows: 1.3e-3 at 0.1 deg
      CHECK(std::abs(s.breaks[i].step_m_per_rad2 - exact) <= kStepRel * std::abs(exact));
    }
    // The criterion: within 0.5 % of the closed form at every pitch.
    constexpr double kSeparationRel = 0.005;
    const double w_fit = separation_speed(c, pitch / 20.0);
    std::printf("arc cam %.2f deg: separation %.6f rad/s fitted, %.6f closed form (%.4f %%)\n", pitch, w_fit, w_exact,
                100.0 * (w_fit / w_exact - 1.0));
    CHECK(std::abs(w_fit - w_exact) <= kSeparationRel * w_exact);
    {
      // The same rows fitted as one C2 curve (the fit before steps were
      // honoured): the overshoot after the flank-nose step lowers it.
      std::vector<double> x, y, dy;
      for (std::size_t i = 0; i + 1 < t.angle_deg.size(); ++i) {
        x.push_back(t.angle_deg[i] * kDeg), y.push_back(t.lift_m[i]), dy.push_back(s.dy_m);
      }
      const SmoothingSpline c2 = SmoothingSpline::fit_periodic(x, y, dy, s.smoothing, 2.0 * kPi);
      struct C2 {
        const SmoothingSpline& f;
        LiftValues at(double th) const {
          const SplineValue v = f.at(th);
          return {v.s, v.ds, v.d2s, 0.0};
        }
      };
      const double w_c2 = separation_speed(C2{c2}, pitch / 20.0);
      std::printf("arc cam %.2f deg: one C2 fit gives %.6f rad/s (%.3f %%)\n", pitch, w_c2, 100.0 * (w_c2 / w_exact - 1.0));
      CHECK(w_c2 < w_fit);
    }
    // No overshoot: beside the flank-nose step the fitted acceleration stays
    // within a small share of the step of the true one.
    const double step = std::abs(s.breaks[1].step_m_per_rad2);
    double worst = 0.0;
    for (int k = -200; k <= 200; ++k) {
      const double b = joint * kDeg + k * pitch * kDeg / 20.0;
      if (std::abs(b - joint * kDeg) < 1e-3 * pitch * kDeg) continue;
      worst = std::max(worst, std::abs(c.at(b).d2s - ArcCam::at(b).d2s));
    }
    std::printf("arc cam %.2f deg: worst acceleration error beside the joint %.3g of the step\n", pitch, worst / step);
    constexpr double kOvershootShare = 0.01;
    CHECK(worst <= kOvershootShare * step);
  }
}

TEST_CASE("smooth rounded tables find no steps", "[table][breaks]") {
  for (const char* law : {"cycloidal", "polynomial_4567", "polynomial_345", "modified_sine", "modified_trapezoidal"}) {
    for (double q : {1e-6, 1e-7, 0.0}) {
      for (double step : {0.5, 1.0}) {
        CAPTURE(law, q, step);
        Case closed;  // the thesis's program D-R-D-R-D 0-30-150-210-330-360 deg
        apply_assignment(closed, std::string("program.motion=") + law);
        const CamProgram p(closed.model.program);
        const TableCurve c(tabulate(p, step, q), true, 0.0, 360.0, std::nullopt, std::nullopt, std::nullopt);
        CHECK(c.summary().breaks.empty());
      }
    }
  }
}

TEST_CASE("the valve cam table finds no steps and keeps its acceleration extremes to 0.2 %", "[table][breaks]") {
  const CamProgram exact(test::valve_cam_truth());
  const LiftTable t = read_lift_table_file(std::string(COSCAD_DATA_DIR) + "/cases/valve_cam_0p5deg.csv", "program.table_file");
  const TableCurve c(t, true, 0.0, 360.0, std::nullopt, std::nullopt, std::nullopt);
  CHECK(c.summary().breaks.empty());
  CHECK(c.summary().smoothed_steps.empty());
  double fit_max = -1e9, fit_min = 1e9, true_max = -1e9, true_min = 1e9;
  for (int k = 0; k < 36000; ++k) {
    const double th = 2.0 * kPi * k / 36000;
    fit_max = std::max(fit_max, c.at(th).d2s), fit_min = std::min(fit_min, c.at(th).d2s);
    true_max = std::max(true_max, exact.at(th).d2s), true_min = std::min(true_min, exact.at(th).d2s);
  }
  constexpr double kExtremeRel = 0.002;  // the bound for the valve cam
  CHECK(std::abs(fit_max - true_max) <= kExtremeRel * true_max);
  CHECK(std::abs(fit_min - true_min) <= kExtremeRel * std::abs(true_min));
}

namespace {
// The thesis's simple harmonic program (D-R-D-R-D 0-30-150-210-330-360,
// 25.4 mm), tabulated every step_deg, q = 0: every digit.
Case simple_harmonic_table(double step_deg, double q) {
  Case law;
  apply_assignment(law, "program.motion=simple_harmonic");
  Case table = law;
  table.model.program.table = std::make_shared<const LiftTable>(tabulate(CamProgram(law.model.program), step_deg, q));
  table.model.program.motion = "table";
  table.program_segments_given = true;
  return table;
}
}  // namespace

TEST_CASE("a simple harmonic table: its end steps are reported, and kept when given", "[table][breaks]") {
  // Simple harmonic motion starts and ends each stroke with s'' = +-(pi^2/2) h / beta^2.
  const double beta = 120.0 * kDeg, h = 0.0254;
  const double end_step = kPi * kPi / 2.0 * h / (beta * beta);
  for (double q : {1e-6, 0.0}) {
    CAPTURE(q);
    const Case table = simple_harmonic_table(0.5, q);
    const Setup smoothed_setup = resolve(table);
    const std::vector<TableFitSummary> smoothed_fits = smoothed_setup.program->table_fits();
    REQUIRE(smoothed_fits.size() == 2);  // the rise and the return, from rest to rest
    for (const TableFitSummary& f : smoothed_fits) {
      CHECK(f.breaks.empty());
      REQUIRE(f.smoothed_steps.size() == 2);  // both ends of the stroke
      for (const TableStep& s : f.smoothed_steps) {
        // The rise starts with +step and ends with +step (-h'' to 0); the
        // return the opposite. One-sided cubics on 8 rows: within 5 sd of the
        // rounding's noise at 1 um; to their truncation with every digit.
        INFO("step " << s.step_m_per_rad2 << " sd " << s.step_sd_m_per_rad2 << " law " << end_step);
        const double tol = q > 0.0 ? 5.0 * s.step_sd_m_per_rad2 : 2e-3 * end_step;
        CHECK(std::abs(std::abs(s.step_m_per_rad2) - end_step) <= tol);
      }
    }
    // Given at the four dwell ends, the steps are kept: the fitted
    // acceleration just inside each stroke is the law's.
    Case kept = table;
    kept.model.program.table_breaks_deg = {30.0, 150.0, 210.0, 330.0};
    const Setup s = resolve(kept);
    const std::vector<TableFitSummary> fits = s.program->table_fits();
    REQUIRE(fits.size() == 2);
    for (const TableFitSummary& f : fits) {
      CHECK(f.breaks.size() == 2);
      CHECK(f.smoothed_steps.empty());
    }
    // The kept steps restart the solvers: each is an acceleration discontinuity.
    const std::vector<double> d = s.program->acceleration_discontinuities();
    for (double deg : {30.0, 150.0, 210.0, 330.0}) {
      CHECK(std::count_if(d.begin(), d.end(), [&](double r) { return std::abs(r - deg * kDeg) <= 1e-9; }) == 1);
    }
    const CamProgram law([] {
      Case c;
      apply_assignment(c, "program.motion=simple_harmonic");
      return c.model.program;
    }());
    for (double deg : {30.5, 149.5, 210.5, 329.5}) {
      CAPTURE(deg);
      const double fitted = s.program->at(deg * kDeg).d2s, truth = law.at(deg * kDeg).d2s;
      // Every digit: to the local cubics' truncation; 1 um: the estimate's noise.
      const double tol = q > 0.0 ? 0.05 : 2e-3;
      CHECK(std::abs(fitted - truth) <= tol * end_step);
    }
  }
}

TEST_CASE("given breaks outside the fit or out of order stop the run naming the key", "[table][breaks]") {
  Case c = simple_harmonic_table(0.5, 1e-6);
  c.model.program.table_breaks_deg = {30.0, 20.0};
  CHECK_THROWS_WITH(resolve(c), Catch::Contains("program.table_breaks_deg[2]") && Catch::Contains("20 deg"));
  c.model.program.table_breaks_deg = {180.0};  // inside the upper dwell
  CHECK_THROWS_WITH(resolve(c), Catch::Contains("program.table_breaks_deg[1]") && Catch::Contains("dwell"));
}

TEST_CASE("a table that starts on a rise starts the follower on the fitted curve", "[table][breaks]") {
  // The arc cam with its angles as in the example (0 deg where the rise
  // begins), lift scaled to 5 % to suit the basic data's cam: the fitted
  // curve at theta_c(0), just below 360 deg, is off rest by the fit's
  // rounding of the step there; the follower starts on it.
  LiftTable t;
  t.source = "arc cam from its rise";
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    t.angle_deg.push_back(360.0 * k / n);
    t.lift_m.push_back(std::round(0.05 * ArcCam::at(std::fmod(360.0 * k / n + 90.0, 360.0) * kDeg).s * 1e6) * 1e-6);
    t.line.push_back(k + 2);
  }
  t.detected_rounding_m = 1e-6;  // rounded to 1 um: the steps are smoothed, the dwell's end rounded
  Case c;
  apply_assignment(c, "program.motion=table");
  c.model.program.table = std::make_shared<const LiftTable>(t);
  const Setup s = resolve(c);
  const CamFollowerSystem& sys = *s.system;
  const std::vector<double> x = sys.initial_state();
  const LiftValues start = s.program->at(x[0]);
  const std::size_t dof = x.size() / 2;
  const double w = sys.derived().omega_rad_per_s;
  std::printf("arc cam from its rise, 1 um: s0 = %.3g m, s0' = %.3g m/rad at theta_c(0)\n", start.s, start.ds);
  REQUIRE(std::abs(start.ds) > 1e-7);  // the case this test is about: off rest at t = 0
  CHECK(x[dof + 2] == start.ds * w);  // roller and follower move with the cam
  CHECK(x[dof + 3] == start.ds * w);
  std::vector<double> dx(x.size());
  sys.rhs(0.0, x, dx);
  // No impact: the roller's acceleration at t = 0 is of the order of the
  // curve's s'' w^2 (an interference of s0 would give K_c s0 / M_r).
  const double accel_scale = std::abs(start.d2s) * w * w + 1.0;
  constexpr double kStartAccelShare = 10.0;
  CHECK(std::abs(dx[dof + 2]) <= kStartAccelShare * accel_scale);
}
