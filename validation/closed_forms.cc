#include "validation/closed_forms.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/jump_speed.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/cam_follower_system.h"
#include "reference/input_error.h"
#include "reference/motion/motion_law.h"

namespace coscad {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRpmPerRadPerS = 60.0 / (2.0 * kPi);

Case with(const Case& base, const std::vector<std::string>& settings) {
  Case c = base;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

// Every stiffness between the cam and the follower, and the shaft's, times
// `factor` (the contact's through eta, K_h ~ 1/eta), from the case's values.
std::vector<std::string> stiffened(const Case& c, double factor) {
  const CamFollowerParameters& p = c.model;
  return {"follower.stiffness_N_per_m=" + format_number(p.follower.stiffness_N_per_m * factor),
          "cam.contact_eta_m2_per_N=" + format_number(p.cam.contact_eta_m2_per_N / factor),
          "camshaft.transverse_stiffness_N_per_m=" + format_number(p.camshaft.transverse_stiffness_N_per_m * factor),
          "camshaft.torsional_stiffness_N_m_per_rad=" +
              format_number(p.camshaft.torsional_stiffness_N_m_per_rad * factor)};
}

// w_rigid [rad/s] of the program: the minimum over s'' < 0 of
// sqrt((F0 + k s) / (-M s'')), on a 0.001 degree scan refined by golden
// section (the minimum is smooth inside a segment), with its cam angle.
struct RigidJump {
  double omega_rad_per_s = std::numeric_limits<double>::infinity();
  double cam_angle_deg = 0.0;
};
RigidJump rigid_jump_speed(const CamProgram& program, double f0, double k, double m) {
  auto speed_sq = [&](double theta) {
    const LiftValues l = program.at(theta);
    return l.d2s < 0.0 ? (f0 + k * l.s) / (-m * l.d2s) : std::numeric_limits<double>::infinity();
  };
  constexpr std::size_t kScan = 360'000;
  const double step = 2.0 * kPi / kScan;
  double best = std::numeric_limits<double>::infinity(), at = 0.0;
  for (std::size_t i = 0; i < kScan; ++i) {
    const double v = speed_sq(i * step);
    if (v < best) best = v, at = i * step;
  }
  double a = at - step, b = at + step;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 80; ++i) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (speed_sq(x1) < speed_sq(x2)) b = x2;
    else a = x1;
  }
  const double theta = 0.5 * (a + b);
  const double v = std::min(best, speed_sq(theta));
  return {std::sqrt(v), (v < best ? theta : at) * 180.0 / kPi};
}

}  // namespace

// Residual vibration, cycloidal. s''(t) = (2 pi h / T^2) sin(a t), a = 2 pi / T,
// on [0, T]. With sin = (e^{iat} - e^{-iat}) / 2i and e^{+-iaT} = 1,
//   integral_0^T sin(a t) e^{-iwt} dt = -(e^{-iwT} - 1) a / (a^2 - w^2),
// of modulus 2 |sin(wT/2)| a / |a^2 - w^2|. So
//   A = (kappa / w) (2 pi h / T^2) 2 |sin(wT/2)| a / |a^2 - w^2|
// and with w = 2 pi r / T, A / (kappa h) = |sin(pi r)| / (pi r |r^2 - 1|)
// (the limit at r = 1 is 1/2, taken below).
double cycloidal_residual_amplitude(double r) {
  if (std::abs(r - 1.0) < 1e-9) return 0.5;
  return std::abs(std::sin(kPi * r)) / (kPi * r * std::abs(r * r - 1.0));
}

// Residual vibration, polynomial rise s = h P(u): integral_0^T p e^{-iwt} dt
// = [-e^{-iwt} sum_k p^(k) / (iw)^(k+1)]_0^T (by parts until p^(k) = 0),
// p = s'' = (h / T^2) P''(u); with b = w T the terms are
// (h / T) P^(k+2)(u) / (ib)^(k+1), and A = (kappa / w) |integral|.
double polynomial_345_residual_amplitude(double r) {
  const double b = 2.0 * kPi * r;
  const std::complex<double> ib(0.0, b);
  // P = 10u^3 - 15u^4 + 6u^5: P'' = 60u - 180u^2 + 120u^3, P''' = 60 - 360u + 360u^2,
  // P'''' = -360 + 720u, P''''' = 720.
  auto sum = [&](double u) {
    const double d[4] = {60 * u - 180 * u * u + 120 * u * u * u, 60 - 360 * u + 360 * u * u, -360 + 720 * u, 720};
    std::complex<double> s = 0.0, power = ib;
    for (double dk : d) {
      s += dk / power;
      power *= ib;
    }
    return s;
  };
  return std::abs(std::exp(-ib) * sum(1.0) - sum(0.0)) / b;
}

nlohmann::json rigid_jump_study(const Case& base) {
  const std::vector<double> levels{1.0, 10.0, 100.0, 1000.0};
  // Resolution of the onset search: 1/8 of the 0.1 % acceptance at ~2000 rpm.
  constexpr double kResolutionRpm = 0.25;
  const std::vector<std::string> off{"follower.friction_coefficient=0", "spring.surge=false",
                                     "spring.damping_ratio=0", "solver.method=rk45", "solver.rtol=1e-8",
                                     "cycles=1"};
  const auto names = thesis_motion_names();
  struct Row {
    RigidJump rigid;
    std::vector<JumpOnset> onsets;
  };
  std::vector<Row> rows(names.size());
  std::vector<Case> cases;
  for (std::size_t law = 0; law < names.size(); ++law) {
    const Case c = with(with(base, off), {"program.motion=" + std::string(names[law])});
    const CamFollowerParameters& p = c.model;
    const double f0 = p.spring.stiffness_N_per_m * p.spring.initial_compression_m;
    const double m = p.follower.roller_mass_kg + p.follower.mass_kg +
                     p.spring.mass_kg * p.spring.irs0_lumped_mass_fraction;
    rows[law].rigid = rigid_jump_speed(CamProgram(p.program), f0, p.spring.stiffness_N_per_m, m);
    rows[law].onsets.resize(levels.size());
    cases.push_back(c);
  }
  // Each index writes its own slot only.
  parallel_for(names.size() * levels.size(), 0, [&](std::size_t i) {
    const std::size_t law = i / levels.size(), level = i % levels.size();
    Case c = with(cases[law], stiffened(cases[law], levels[level]));
    // Start just below the rigid speed: the elastic onsets lie within a few
    // per cent of it, so the bracket is found in one or two tries.
    c.model.speed_rpm = 0.95 * rows[law].rigid.omega_rad_per_s * kRpmPerRadPerS;
    rows[law].onsets[level] = find_jump_onset(c, kResolutionRpm);
  });
  nlohmann::json laws = nlohmann::json::object();
  for (std::size_t law = 0; law < names.size(); ++law) {
    const double rigid_rpm = rows[law].rigid.omega_rad_per_s * kRpmPerRadPerS;
    nlohmann::json onset = nlohmann::json::array(), gap = nlohmann::json::array();
    for (const JumpOnset& j : rows[law].onsets) {
      onset.push_back(j.found ? nlohmann::json(j.onset_rpm) : nlohmann::json(nullptr));
      gap.push_back(j.found ? nlohmann::json((j.onset_rpm - rigid_rpm) / rigid_rpm) : nlohmann::json(nullptr));
    }
    laws[std::string(names[law])] = {{"rigid_rpm", rigid_rpm},
                                     {"rigid_cam_angle_deg", rows[law].rigid.cam_angle_deg},
                                     {"onset_rpm", onset},
                                     {"relative_gap", gap},
                                     {"stiffest_onset_rpm", onset.back()},
                                     {"stiffest_relative_gap", gap.back()}};
  }
  return {{"stiffness_factors", levels}, {"resolution_rpm", kResolutionRpm}, {"motions", laws}};
}

nlohmann::json residual_vibration_study(const Case& base) {
  // A soft follower link puts the rise at a few natural periods (r ~ 3.5 at
  // 1500 rpm), where the residual is large and far from its zeros.
  constexpr double kFollowerLink_N_per_m = 9e5;
  constexpr double kStiffer = 100.0;
  Case c0 = with(base, {"follower.friction_coefficient=0", "spring.surge=false", "spring.damping_ratio=0",
                        "follower.damping_ratio=0", "camshaft.transverse_damping_N_s_per_m=0",
                        "camshaft.torsional_damping_N_m_s_per_rad=0", "camshaft.bearing_damping_N_m_s_per_rad=0",
                        "cycles=1", "solver.method=rk45", "solver.rtol=1e-10", "solver.atol=1e-14",
                        "solver.output_step_deg=0.05"});
  c0 = with(c0, stiffened(c0, kStiffer));
  apply_assignment(c0, "follower.stiffness_N_per_m=" + format_number(kFollowerLink_N_per_m));
  nlohmann::json out = nlohmann::json::object();
  for (const char* motion : {"cycloidal", "polynomial_345"}) {
    const Case c = with(c0, {std::string("program.motion=") + motion});
    const SimulationResult r = simulate_case(c);
    const CamFollowerParameters& p = r.resolved.model;
    const CamProgram program(p.program);
    // The first rise and the dwell after it.
    std::size_t rise = 0;
    while (program.segments()[rise].kind != SegmentKind::rise) ++rise;
    const Segment& s = program.segments()[rise];
    const Segment& dwell = program.segments()[rise + 1];
    if (dwell.kind != SegmentKind::dwell) {
      throw_input_error("residual_vibration: program", "a dwell after the first rise", "another segment");
    }
    const double w = r.derived.omega_rad_per_s;
    const double k_total = p.follower.stiffness_N_per_m + p.spring.stiffness_N_per_m;
    const double wn = std::sqrt(k_total / r.derived.follower_mass_kg);
    const double kappa = p.follower.stiffness_N_per_m / k_total;
    const double duration = (s.end_rad - s.start_rad) / w;
    const double ratio = wn * duration / (2.0 * kPi);
    const double closed = (std::string(motion) == "cycloidal" ? cycloidal_residual_amplitude(ratio)
                                                              : polynomial_345_residual_amplitude(ratio)) *
                          kappa * s.travel_m;
    // Amplitude on the dwell from each sample: sqrt((y3''/wn^2)^2 + (y3'/wn)^2).
    const std::size_t n = r.state_size, dof = n / 2;
    double lo = 1e300, hi = 0.0, sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < r.cycle.size(); ++i) {
      const SystemSample& x = r.cycle[i];
      const double theta = x.cam_angle_rad;
      if (theta < dwell.start_rad || theta > dwell.end_rad) continue;
      const double a = x.follower_accel_m_per_s2 / (wn * wn);
      const double v = r.states[i * n + dof + 3] / wn;
      const double amp = std::hypot(a, v);
      lo = std::min(lo, amp), hi = std::max(hi, amp), sum += amp, ++count;
    }
    if (count == 0) throw_input_error("residual_vibration: output grid", "samples on the dwell", "none");
    const double mean = sum / static_cast<double>(count);
    out[motion] = {{"natural_frequency_rad_per_s", wn},
                   {"rise_periods", ratio},
                   {"kappa", kappa},
                   {"closed_form_amplitude_m", closed},
                   {"amplitude_m", mean},
                   {"amplitude_spread_m", hi - lo},
                   {"relative_error", (mean - closed) / closed}};
  }
  return out;
}

nlohmann::json spring_modes_study(const Case& c) {
  const SpringParameters& sp = c.model.spring;
  const std::array<double, 3> lumped = spring_chain_closed_form_modes(sp);
  nlohmann::json modes = nlohmann::json::array();
  for (int n = 1; n <= 3; ++n) {
    const double exact = n * kPi * std::sqrt(sp.stiffness_N_per_m / sp.mass_kg);
    modes.push_back({{"mode", n},
                     {"three_mass_rad_per_s", lumped[n - 1]},
                     {"continuous_rad_per_s", exact},
                     {"discretisation_error", (lumped[n - 1] - exact) / exact}});
  }
  return {{"modes", modes},
          {"note", "A.12's chain of three masses against the uniform spring fixed at both ends "
                   "(wave equation, n pi sqrt(K_rs/M_rs)): a figure to read, not a check"}};
}

}  // namespace coscad
