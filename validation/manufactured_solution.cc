#include "validation/manufactured_solution.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "reference/contact.h"
#include "reference/input_error.h"
#include "reference/kinematics.h"
#include "solvers/cvode_integrator.h"
#include "solvers/dop853_integrator.h"
#include "solvers/rk45_integrator.h"
#include "solvers/rk4_integrator.h"
#include "validation/studies.h"

namespace coscad {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// The manufactured interval: the middle of the basic data's 30-150 degree
// rise, where the cycloidal follower velocity is at least half its peak (so
// y3' > 0 and the guide friction keeps one sign) and the profile curvature,
// hence K_h, changes along the way.
constexpr double kFirstDeg = 50.0;
constexpr double kLastDeg = 130.0;

// Amplitudes of the manufactured perturbations (SI) and their frequencies in
// multiples of the drive speed w: small enough that the contact force stays
// well above zero (a2 K_h is ~1/3 of the preload), distinct frequencies so
// that no coordinate is a multiple of another.
constexpr double kTheta = 1e-3;    // rad, cam angle about w t
constexpr double kShaft = 5e-8;    // m, y1
constexpr double kContact = 1e-7;  // m, contact deflection of the roller
constexpr double kFollower = 2e-6; // m, y3 about the lift
constexpr double kChain = 1e-5;    // m, y4..y6 about their share of the lift
constexpr double kThetaHarmonic = 7, kShaftHarmonic = 11, kContactHarmonic = 13, kFollowerHarmonic = 9;
constexpr double kChainHarmonic[3] = {5, 6, 4};
constexpr double kChainShare[3] = {0.75, 0.5, 0.25};

// a sin(k w t) and its first two time derivatives.
struct Wave {
  double v, d1, d2;
};
Wave wave(double amplitude, double harmonic, double w, double t) {
  const double k = harmonic * w;
  return {amplitude * std::sin(k * t), amplitude * k * std::cos(k * t), -amplitude * k * k * std::sin(k * t)};
}

double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

}  // namespace

ManufacturedSolution::ManufacturedSolution(const CamFollowerSystem& system) : system_(system) {
  if (!system.surge()) {
    throw_input_error("manufactured solution: spring.surge", "true (the seven-degree-of-freedom model)", "false");
  }
  const CamProgram& program = system.program();
  const std::size_t a = program.segment_index(kFirstDeg * kDeg), b = program.segment_index(kLastDeg * kDeg);
  if (a != b || program.segments()[a].kind != SegmentKind::rise) {
    throw_input_error("manufactured solution: program", "one rise covering 50-130 degrees", "another program");
  }
  const double w = system.derived().omega_rad_per_s;
  t_begin_ = kFirstDeg * kDeg / w;
  t_end_ = kLastDeg * kDeg / w;
}

void ManufacturedSolution::positions(double t, double* q, double* dq, double* d2q) const {
  const double w = system_.derived().omega_rad_per_s;
  const Wave th = wave(kTheta, kThetaHarmonic, w, t);
  q[0] = w * t + th.v;
  dq[0] = w + th.d1;
  d2q[0] = th.d2;
  // The lift along theta*(t): s, ds/dt, d2s/dt2 by the chain rule.
  const LiftValues l = system_.lift().at(q[0]);
  const double s = l.s, s1 = l.ds * dq[0], s2 = l.d2s * dq[0] * dq[0] + l.ds * d2q[0];
  const Wave y1 = wave(kShaft, kShaftHarmonic, w, t);
  const Wave dc = wave(kContact, kContactHarmonic, w, t);
  const Wave y3 = wave(kFollower, kFollowerHarmonic, w, t);
  q[1] = y1.v, dq[1] = y1.d1, d2q[1] = y1.d2;
  q[2] = s + y1.v - dc.v, dq[2] = s1 + y1.d1 - dc.d1, d2q[2] = s2 + y1.d2 - dc.d2;
  q[3] = s + y3.v, dq[3] = s1 + y3.d1, d2q[3] = s2 + y3.d2;
  for (int i = 0; i < 3; ++i) {
    const Wave c = wave(kChain, kChainHarmonic[i], w, t);
    q[4 + i] = kChainShare[i] * s + c.v;
    dq[4 + i] = kChainShare[i] * s1 + c.d1;
    d2q[4 + i] = kChainShare[i] * s2 + c.d2;
  }
}

std::array<double, 14> ManufacturedSolution::state(double t) const {
  std::array<double, 14> x{};
  double d2q[7];
  positions(t, x.data(), x.data() + 7, d2q);
  return x;
}

std::array<double, 14> ManufacturedSolution::source(double t) const {
  std::array<double, 14> x{};
  double d2q[7], a[7];
  positions(t, x.data(), x.data() + 7, d2q);
  documented_accelerations(t, x, a);
  std::array<double, 14> s{};
  for (int i = 0; i < 7; ++i) s[7 + i] = d2q[i] - a[i];
  return s;
}

double ManufacturedSolution::contact_force_N(std::span<const double> x) const {
  const DerivedProperties& d = system_.derived();
  const LiftValues l = system_.lift().at(x[0]);
  const double tan_phi = (l.ds - d.geometry.offset_m) / (d.geometry.y0_m + l.s);
  const double cos2_phi = 1.0 / (1.0 + tan_phi * tan_phi);
  const double k_h = contact_stiffness(d.contact, profile_curvature_radius(d.geometry, l));  // (4.8)-(4.11)
  return k_h * cos2_phi * (l.s + x[1] - x[2]) + d.preload_N;                                // (4.4)
}

void ManufacturedSolution::documented_accelerations(double t, std::span<const double> x, double* a) const {
  const DerivedProperties& d = system_.derived();
  const CamFollowerParameters& p = system_.parameters();
  const double* q = x.data();
  const double* v = x.data() + 7;
  const LiftValues l = system_.lift().at(q[0]);
  const double tan_phi = (l.ds - d.geometry.offset_m) / (d.geometry.y0_m + l.s);
  const double fv = std::max(0.0, contact_force_N(x));                 // F_v, jump clamp
  const double friction = d.friction_factor * fv * std::abs(tan_phi) * sign(v[3]);  // C_cb F_c |sin phi| (2A+B)/B
  const double torque = fv * l.ds;                                     // T_c = F_v ds/dtheta
  const double w = d.omega_rad_per_s;
  const CamshaftParameters& cs = p.camshaft;
  a[0] = (cs.torsional_stiffness_N_m_per_rad * (w * t - q[0]) + cs.torsional_damping_N_m_s_per_rad * (w - v[0]) -
          cs.bearing_damping_N_m_s_per_rad * v[0] - torque) /
         d.total_inertia_kg_m2;
  a[1] = (-cs.transverse_damping_N_s_per_m * v[1] - cs.transverse_stiffness_N_per_m * q[1] - fv + d.preload_N) /
         d.total_mass_kg;
  const double link = d.follower_damping_N_s_per_m * (v[2] - v[3]) + p.follower.stiffness_N_per_m * (q[2] - q[3]);
  a[2] = (-link + fv - d.preload_N) / p.follower.roller_mass_kg;
  const SpringChain& c = d.chain;
  // Element k of the chain (0 at the ground, 3 at the follower) between
  // coordinates; y4 is next to the follower, y6 next to the ground.
  const double f4 = c.damping_N_s_per_m[3] * (v[3] - v[4]) + c.stiffness_N_per_m[3] * (q[3] - q[4]);
  const double f3 = c.damping_N_s_per_m[2] * (v[4] - v[5]) + c.stiffness_N_per_m[2] * (q[4] - q[5]);
  const double f2 = c.damping_N_s_per_m[1] * (v[5] - v[6]) + c.stiffness_N_per_m[1] * (q[5] - q[6]);
  const double f1 = c.damping_N_s_per_m[0] * v[6] + c.stiffness_N_per_m[0] * q[6];
  a[3] = (link - f4 - p.follower.work_load_N - friction) / d.follower_mass_kg;
  a[4] = (f4 - f3) / c.mass_kg[2];
  a[5] = (f3 - f2) / c.mass_kg[1];
  a[6] = (f2 - f1) / c.mass_kg[0];
}

void ManufacturedSystem::rhs(double t, std::span<const double> x, std::span<double> dxdt) const {
  model->rhs(t, x, dxdt);
  const std::array<double, 14> s = solution->source(t);
  for (std::size_t i = 7; i < 14; ++i) dxdt[i] += s[i];
}

namespace {

struct ErrorMeter {
  const ManufacturedSolution& ms;
  double max_error_N = 0.0;
  double max_force_N = 0.0;
  void operator()(double t, std::span<const double> x) {
    const std::array<double, 14> exact = ms.state(t);
    const double f = ms.contact_force_N(exact);
    max_force_N = std::max(max_force_N, std::abs(f));
    max_error_N = std::max(max_error_N, std::abs(ms.contact_force_N(x) - f));
  }
};

std::vector<double> start(const ManufacturedSolution& ms) {
  const std::array<double, 14> x = ms.state(ms.t_begin());
  return {x.begin(), x.end()};
}

// The number of fixed steps of about step_deg over the interval.
std::size_t fixed_steps(double step_deg) {
  return static_cast<std::size_t>(std::llround((kLastDeg - kFirstDeg) / step_deg));
}

ErrorMeter run_rk4(const ManufacturedSystem& sys, const ManufacturedSolution& ms, double step_deg) {
  const std::size_t steps = fixed_steps(step_deg);
  const double dt = (ms.t_end() - ms.t_begin()) / static_cast<double>(steps);
  std::vector<double> x = start(ms);
  ErrorMeter meter{ms};
  Rk4Integrator().integrate(sys, x, ms.t_begin(), dt, steps, meter);
  return meter;
}

// Output grid every 0.1 degree of drive angle over the interval.
std::vector<double> grid(const ManufacturedSolution& ms) {
  const std::size_t n = static_cast<std::size_t>(std::llround((kLastDeg - kFirstDeg) / 0.1));
  return uniform_grid(ms.t_begin(), (ms.t_end() - ms.t_begin()) / static_cast<double>(n), n);
}

// `integrate(x, grid, meter)` from the exact start over the 0.1 deg grid.
template <class Integrate>
ErrorMeter run_on_grid(const ManufacturedSolution& ms, Integrate integrate) {
  const std::vector<double> g = grid(ms);
  std::vector<double> x = start(ms);
  ErrorMeter meter{ms};
  integrate(x, g, meter);
  return meter;
}

ErrorMeter run_rk45(const ManufacturedSystem& sys, const ManufacturedSolution& ms, double rtol, double atol,
                    double beta) {
  Rk45Options o;
  o.rtol = rtol, o.atol = atol, o.beta = beta;
  return run_on_grid(ms, [&](std::vector<double>& x, const std::vector<double>& g, ErrorMeter& m) {
    Rk45Integrator(o).integrate(sys, x, ms.t_begin(), g.back(), g, m);
  });
}

ErrorMeter run_dop853(const ManufacturedSystem& sys, const ManufacturedSolution& ms, double rtol, double atol) {
  Dop853Options o;
  o.rtol = rtol, o.atol = atol;
  return run_on_grid(ms, [&](std::vector<double>& x, const std::vector<double>& g, ErrorMeter& m) {
    Dop853Integrator(o).integrate(sys, x, ms.t_begin(), g.back(), g, m);
  });
}

// DOP853 in fixed steps of step_deg, the error at every step end (not on
// the grid: the dense output is of order 7, the step of order 8).
ErrorMeter run_dop853_fixed(const ManufacturedSystem& sys, const ManufacturedSolution& ms, double step_deg) {
  Dop853Options o;
  o.fixed_step = (ms.t_end() - ms.t_begin()) / static_cast<double>(fixed_steps(step_deg));
  std::vector<double> x = start(ms);
  ErrorMeter meter{ms};
  Dop853Integrator(o).integrate(sys, x, ms.t_begin(), ms.t_end(), {}, [](double, std::span<const double>) {},
                                NoEvents{}, [](double, std::span<double>, std::size_t, int) {},
                                [&](const Dop853DenseOutput& step) { meter(step.t_end(), step.state_end()); });
  return meter;
}

ErrorMeter run_cvode(const ManufacturedSystem& sys, const ManufacturedSolution& ms, double rtol, double atol,
                     CvodeMethod method) {
  CvodeOptions o;
  o.rtol = rtol, o.atol = atol, o.method = method;
  return run_on_grid(ms, [&](std::vector<double>& x, const std::vector<double>& g, ErrorMeter& m) {
    CvodeIntegrator(o).integrate(sys, x, ms.t_begin(), g.back(), g, m, NoEvents{},
                                 [](double, std::span<double>, std::size_t, int) {});
  });
}

// An adaptive solver's errors against rtol and its run at the case's settings.
nlohmann::json adaptive_json(const std::vector<double>& rtols, double atol_per_rtol, const std::vector<double>& errors,
                             const SolverSettings& settings, const ErrorMeter& at_default) {
  return {{"rtol", rtols},
          {"atol_per_rtol", atol_per_rtol},
          {"error_N", errors},
          {"slope", log_log_slope(rtols, errors)},
          {"default", {{"rtol", settings.rtol},
                       {"atol", settings.atol},
                       {"error_N", at_default.max_error_N},
                       {"relative_error", at_default.max_error_N / at_default.max_force_N}}}};
}

}  // namespace

nlohmann::json manufactured_study(const Case& base) {
  Case c = base;
  apply_assignment(c, "spring.surge=true");
  const CamFollowerSystem model(c.model);
  const ManufacturedSolution ms(model);
  const ManufacturedSystem sys{&model, &ms};

  // What the trajectory exercises: contact kept, K_h varying, friction one-signed.
  // And the model's accelerations against the documented ones along x*,
  // each coordinate relative to its largest documented value.
  double f_min = 1e300, f_max = -1e300, k_min = 1e300, k_max = -1e300, v3_min = 1e300, source_max = 0.0;
  std::array<double, 7> a_scale{}, a_diff{};
  for (int i = 0; i <= 800; ++i) {
    const double t = ms.t_begin() + (ms.t_end() - ms.t_begin()) * i / 800.0;
    const std::array<double, 14> x = ms.state(t);
    const double f = ms.contact_force_N(x);
    f_min = std::min(f_min, f), f_max = std::max(f_max, f);
    const double k = model.sample(t, x).contact_stiffness_N_per_m;
    k_min = std::min(k_min, k), k_max = std::max(k_max, k);
    v3_min = std::min(v3_min, x[10]);
    const std::array<double, 14> s = ms.source(t);
    for (int j = 7; j < 14; ++j) source_max = std::max(source_max, std::abs(s[j]));
    double dx[14], a[7];
    model.rhs(t, x, std::span<double>(dx, 14));
    ms.documented_accelerations(t, x, a);
    for (int k = 0; k < 7; ++k) {
      a_scale[k] = std::max(a_scale[k], std::abs(a[k]));
      a_diff[k] = std::max(a_diff[k], std::abs(dx[7 + k] - a[k]));
    }
  }
  double model_vs_documented = 0.0;
  for (int k = 0; k < 7; ++k) model_vs_documented = std::max(model_vs_documented, a_diff[k] / a_scale[k]);
  nlohmann::json j;
  j["exact"] = {{"cam_angle_deg", {kFirstDeg, kLastDeg}},
                {"contact_force_N", {{"min", f_min}, {"max", f_max}}},
                {"contact_stiffness_N_per_m", {{"min", k_min}, {"max", k_max}}},
                {"follower_velocity_min_m_per_s", v3_min},
                {"source_max_abs", source_max},
                {"model_vs_documented_relative", model_vs_documented}};

  // RK4: error against the exact solution at every step.
  const std::vector<double> steps{0.1, 0.05, 0.025, 0.0125};
  std::vector<double> e4;
  for (double h : steps) e4.push_back(run_rk4(sys, ms, h).max_error_N);
  std::vector<double> orders;
  for (std::size_t i = 0; i + 1 < e4.size(); ++i) orders.push_back(std::log2(e4[i] / e4[i + 1]));
  const ErrorMeter rk4_default = run_rk4(sys, ms, c.solver.step_deg);
  j["rk4"] = {{"steps_deg", steps},
              {"error_N", e4},
              {"observed_order", orders},
              {"finest_observed_order", orders.back()},
              {"default", {{"step_deg", c.solver.step_deg},
                           {"error_N", rk4_default.max_error_N},
                           {"relative_error", rk4_default.max_error_N / rk4_default.max_force_N}}}};

  // DOP853: error against the exact solution at every step end, fixed
  // steps. Below 0.08 deg the error meets the rounding floor (~5e-9 N, a
  // compression of 5e-17 m on positions of 0.025 m); above 0.4 deg the
  // stiffest mode (1.15e5 rad/s) leaves the stability region.
  const std::vector<double> steps8{0.4, 0.2, 0.1, 0.08};
  std::vector<double> e8;
  for (double h : steps8) e8.push_back(run_dop853_fixed(sys, ms, h).max_error_N);
  std::vector<double> orders8;
  for (std::size_t i = 0; i + 1 < e8.size(); ++i) {
    orders8.push_back(std::log(e8[i] / e8[i + 1]) / std::log(steps8[i] / steps8[i + 1]));
  }

  // RK45, DOP853 and CVODE: error against tolerance.
  const std::vector<double> rtols{1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  constexpr double kAtolPerRtol = 1e-4;  // the scale of the lift (~1e-2 m) times a margin of 100
  std::vector<double> e45, ecv, e853;
  const CvodeMethod method = c.solver.cvode_method;
  for (double r : rtols) {
    e45.push_back(run_rk45(sys, ms, r, kAtolPerRtol * r, c.solver.rk45_beta).max_error_N);
    ecv.push_back(run_cvode(sys, ms, r, kAtolPerRtol * r, method).max_error_N);
    e853.push_back(run_dop853(sys, ms, r, kAtolPerRtol * r).max_error_N);
  }
  const ErrorMeter rk45_default = run_rk45(sys, ms, c.solver.rtol, c.solver.atol, c.solver.rk45_beta);
  const ErrorMeter cvode_default = run_cvode(sys, ms, c.solver.rtol, c.solver.atol, method);
  j["rk45"] = adaptive_json(rtols, kAtolPerRtol, e45, c.solver, rk45_default);
  j["cvode"] = adaptive_json(rtols, kAtolPerRtol, ecv, c.solver, cvode_default);
  const ErrorMeter dop853_default = run_dop853(sys, ms, c.solver.rtol, c.solver.atol);
  j["dop853"] = adaptive_json(rtols, kAtolPerRtol, e853, c.solver, dop853_default);
  j["dop853"]["fixed"] = {{"steps_deg", steps8},
                          {"error_N", e8},
                          {"observed_order", orders8},
                          {"finest_observed_order", orders8.back()}};
  return j;
}

}  // namespace coscad
