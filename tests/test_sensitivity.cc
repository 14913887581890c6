// Local sensitivity (engine/sensitivity.h) against independent paths: the
// slope of a three-point sweep (engine/sweep.h) for the basic case, and in
// the rigid limit the elasticities of the jump speed against the closed
// form of data/analytic/rigid_jump.csv; the Morris screening
// (engine/morris.h) to the bit across thread counts; bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/morris.h"
#include "engine/sensitivity.h"
#include "engine/sweep.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "input_error_message.h"

using namespace coscad;
using coscad::test::message_of;

namespace {

const CriterionDerivative& derivative_of(const SensitivityResult& r, const std::string& key, const std::string& criterion) {
  for (const KeySensitivity& k : r.keys) {
    if (k.key != key) continue;
    for (const CriterionDerivative& d : k.criteria) {
      if (d.criterion == criterion) return d;
    }
  }
  FAIL("no derivative of " << criterion << " to " << key);
  throw std::logic_error("unreachable");
}

double at(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* v = json_at(j, dotted);
  REQUIRE(v);
  return v->get<double>();
}

}  // namespace

TEST_CASE("sensitivity derivatives agree with three-point sweeps for the basic case", "[sensitivity]") {
  // The acceptance: within 2 % of the sweep's slope, or the stated
  // error where that is larger (an extremum whose argmax moves between grid
  // samples: the sweep differences the grid extremum, the derivative is at
  // fixed argmax, and the error states their distance).
  constexpr double kRtol = 0.02;
  const std::vector<std::string> keys{"speed_rpm",
                                      "follower.mass_kg",
                                      "spring.stiffness_N_per_m",
                                      "spring.initial_compression_m",
                                      "program.lift_m",
                                      "follower.friction_coefficient",
                                      "cam.base_circle_diameter_m",
                                      "follower.stiffness_N_per_m",
                                      "camshaft.torsional_stiffness_N_m_per_rad"};
  const std::vector<std::string> criteria{"contact_force_N.rise_max", "cam_torque_N_m.rise_max"};
  SensitivityOptions o;
  o.keys = keys;
  o.criteria = criteria;
  const SensitivityResult r = local_sensitivity(Case{}, o);
  REQUIRE(r.keys.size() == keys.size());
  CHECK(r.case_run.solver.method == SolverMethod::rk45);
  std::size_t checked = 0;
  for (const KeySensitivity& k : r.keys) {
    // The sweep over x - h, x, x + h on the same solver (the sensitivity's
    // larger step h); its slope is the central difference of the outer points.
    SweepOptions so;
    so.key = k.key;
    so.values = {format_number(k.value - k.step), format_number(k.value), format_number(k.value + k.step)};
    const nlohmann::json sweep = run_sweep(r.case_run, so);
    const double lo = std::stod(so.values[0]), hi = std::stod(so.values[2]);
    for (const std::string& name : criteria) {
      const double slope = (at(sweep["points"][2]["criteria"], name) - at(sweep["points"][0]["criteria"], name)) / (hi - lo);
      const CriterionDerivative& d = derivative_of(r, k.key, name);
      INFO(k.key << " -> " << name << ": derivative " << d.derivative << " +- " << d.error << ", sweep slope " << slope
                 << (d.argmax_moved ? " (argmax moved)" : ""));
      CHECK(std::abs(d.derivative - slope) <= std::max(kRtol * std::abs(slope), d.error));
      // The nominal point of the sweep is the sensitivity's nominal run.
      CHECK(at(sweep["points"][1]["criteria"], name) == d.value);
      ++checked;
    }
  }
  CHECK(checked == keys.size() * criteria.size());
  // The elasticity is (x / f) df/dx.
  const CriterionDerivative& m = derivative_of(r, "follower.mass_kg", "contact_force_N.rise_max");
  CHECK(m.elasticity == Approx(0.34 / m.value * m.derivative).epsilon(1e-14));
}

TEST_CASE("jump-speed elasticities in the rigid limit match the closed form", "[sensitivity][jump]") {
  // data/analytic/rigid_jump.csv: a rigid follower of mass M = M_r + M_f on a
  // spring of rate k and preload F0 = k delta jumps first at
  //   w_rigid = min over s'' < 0 of sqrt((F0 + k s) / (-M s'')).
  // At the argmin theta* (fixed: the envelope theorem), the elasticities are
  //   (delta / w) dw/d delta = F0 / (2 (F0 + k s*)),   (M_f / w) dw/dM_f = -M_f / (2 M).
  // The model approaches it with friction, surge and spring damping off and
  // the follower, contact and shaft stiffnesses 100 times the basic data's
  // (the rigid_jump study's convergence: the onset is within 0.1 % there).
  constexpr double kRtol = 0.01;  // the acceptance
  Case c;
  // speed_rpm: the search for the onset starts near it.
  for (const char* s : {"speed_rpm=2200", "follower.friction_coefficient=0", "spring.surge=false", "spring.damping_ratio=0", "cycles=1",
                        "follower.stiffness_N_per_m=1.751e10", "cam.contact_eta_m2_per_N=4.4e-14",
                        "camshaft.transverse_stiffness_N_per_m=2.6e11", "camshaft.torsional_stiffness_N_m_per_rad=2.26e6"}) {
    apply_assignment(c, s);
  }
  SensitivityOptions o;
  o.keys = {"spring.initial_compression_m", "follower.mass_kg"};
  o.criteria = {kJumpOnsetCriterion};
  const SensitivityResult r = local_sensitivity(c, o);
  REQUIRE(r.jump_onset_rpm);

  const CamFollowerParameters& p = c.model;
  const CamProgram program(p.program);
  const double k = p.spring.stiffness_N_per_m, f0 = k * p.spring.initial_compression_m;
  const double m = p.follower.roller_mass_kg + p.follower.mass_kg;
  double best = std::numeric_limits<double>::infinity(), s_star = 0.0;
  constexpr int kScan = 360'000;  // 0.001 degree
  for (int i = 0; i < kScan; ++i) {
    const LiftValues l = program.at(2.0 * std::numbers::pi * i / kScan);
    if (!(l.d2s < 0.0)) continue;
    const double v = (f0 + k * l.s) / (-m * l.d2s);
    if (v < best) best = v, s_star = l.s;
  }
  const double rigid_rpm = std::sqrt(best) * 30.0 / std::numbers::pi;
  const double e_preload = f0 / (2.0 * (f0 + k * s_star));
  const double e_mass = -p.follower.mass_kg / (2.0 * m);
  INFO("onset " << *r.jump_onset_rpm << " rpm, rigid " << rigid_rpm << " rpm");
  CHECK(*r.jump_onset_rpm == Approx(rigid_rpm).epsilon(2e-3));
  const CriterionDerivative& dp = derivative_of(r, "spring.initial_compression_m", kJumpOnsetCriterion);
  const CriterionDerivative& dm = derivative_of(r, "follower.mass_kg", kJumpOnsetCriterion);
  INFO("preload: " << dp.elasticity << " against " << e_preload << "; follower mass: " << dm.elasticity << " against "
                   << e_mass);
  CHECK(dp.elasticity == Approx(e_preload).epsilon(kRtol));
  CHECK(dm.elasticity == Approx(e_mass).epsilon(kRtol));
}

TEST_CASE("the default keys are the model's physical numeric keys with a value", "[sensitivity]") {
  const std::vector<std::string> keys = default_sensitivity_keys(Case{});
  auto has = [&](const std::string& k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); };
  CHECK(has("speed_rpm"));
  CHECK(has("follower.mass_kg"));
  CHECK(has("spring.initial_compression_m"));
  CHECK(has("camshaft.torsional_stiffness_N_m_per_rad"));
  CHECK_FALSE(has("solver.rtol"));
  CHECK_FALSE(has("cycles"));
  CHECK_FALSE(has("cam.offset_m"));  // 0 in the basic data: no relative step
  CHECK_FALSE(has("cam.pressure_angle_limit_deg"));
  CHECK_FALSE(has("lift_error.waviness_sd_m"));  // no lift error in the basic data
  Case with_error;
  apply_assignment(with_error, "lift_error.mode=simulated");
  const std::vector<std::string> more = default_sensitivity_keys(with_error);
  CHECK(std::find(more.begin(), more.end(), "lift_error.waviness_sd_m") != more.end());
}

TEST_CASE("sensitivity refuses bad keys, criteria and steps, naming the input", "[sensitivity][input]") {
  auto run = [](std::vector<std::string> keys, std::vector<std::string> criteria = {"rms_deviation_m_per_s2"},
                double step = 1e-3) {
    return message_of([&] {
      SensitivityOptions o;
      o.keys = keys, o.criteria = criteria, o.relative_step = step;
      local_sensitivity(Case{}, o);
    });
  };
  CHECK(run({"follower.mas_kg"}) == "--keys: expected a case key of `coscad keys` (a number), got 'follower.mas_kg'");
  CHECK(run({"program.motion"}) ==
        "--keys program.motion: expected a numeric case key (not an integer, text, flag or list), got a key of another type");
  CHECK(run({"cycles"}).find("--keys cycles: expected a numeric case key") == 0);
  CHECK(run({"cam.offset_m"}) == "--keys cam.offset_m: expected a key with a nonzero value (the step is relative to it), got 0");
  CHECK(run({"follower.mass_kg"}, {}, 0.5) == "--step: expected a relative step in (0, 0.1], got 0.5");
  CHECK(run({"follower.mass_kg"}, {"contact_force_N.rise_mux"}).find("contact_force_N.rise_mux") != std::string::npos);
}

TEST_CASE("a step that would leave the key's range is shrunk inside it", "[sensitivity]") {
  // spring.irs0_lumped_mass_fraction lies in [0, 1]: at 0.9995 a step of
  // 1e-3 x would pass 1, so it is halved until it fits.
  Case c;
  apply_assignment(c, "spring.surge=false");
  apply_assignment(c, "spring.irs0_lumped_mass_fraction=0.9995");
  SensitivityOptions o;
  o.keys = {"spring.irs0_lumped_mass_fraction"};
  o.criteria = {"rms_deviation_m_per_s2"};
  o.keep_solver = true;  // the step is the point here, not the accuracy
  const SensitivityResult r = local_sensitivity(c, o);
  REQUIRE(r.keys.size() == 1);
  CHECK(r.keys[0].step < 1e-3 * 0.9995);
  CHECK(r.keys[0].value + r.keys[0].step <= 1.0);
}

TEST_CASE("Morris screening over the lift-error tolerances is the same to the bit for any thread count", "[sensitivity][morris]") {
  Case c;
  apply_assignment(c, "lift_error.mode=simulated");
  MorrisOptions o;
  o.ranges = parse_ranges(
      "# the size and waviness tolerances of the thesis's Tables 6.18-6.19\n"
      "key,low,high\n"
      "lift_error.size_tolerance_m,0,2.54e-5\n"
      "lift_error.waviness_sd_m,3.81e-7,1.524e-6\n"
      "lift_error.waviness_sd_dwell_m,1e-8,4e-8\n",
      "ranges.csv");
  o.criteria = {"contact_force_N.max", "rms_deviation_m_per_s2"};
  o.trajectories = 4;
  o.threads = 1;
  const nlohmann::json one = morris_to_json(morris_screening(c, o));
  o.threads = 2;
  const nlohmann::json two = morris_to_json(morris_screening(c, o));
  o.threads = 3;
  const nlohmann::json three = morris_to_json(morris_screening(c, o));
  CHECK(one.dump() == two.dump());
  CHECK(one.dump() == three.dump());
  CHECK(one["simulations"] == 4 * (3 + 1));
  // Every key moved once per trajectory, and the tolerances do move the
  // criteria: the waviness drives the RMS deviation.
  for (const nlohmann::json& e : one["criteria"]["rms_deviation_m_per_s2"]["keys"]) CHECK(e["mu_star"].get<double>() > 0.0);
  // Another seed draws other trajectories.
  o.seed = 2;
  CHECK(morris_to_json(morris_screening(c, o)).dump() != one.dump());
}

TEST_CASE("a ranges file is refused with the file, line, expected and received", "[sensitivity][input]") {
  auto parse = [](const std::string& text) { return message_of([&] { parse_ranges(text, "r.csv"); }); };
  CHECK(parse("follower.mas_kg,0.3,0.4\n") == "r.csv:1: expected a case key of `coscad keys`, got 'follower.mas_kg'");
  CHECK(parse("# tolerances\nprogram.motion,1,2\n") == "r.csv:2: program.motion: expected a numeric key, got a key of another type");
  CHECK(parse("follower.mass_kg,0.3\n") == "r.csv:1: expected three cells: key,low,high, got 'follower.mass_kg,0.3'");
  CHECK(parse("follower.mass_kg,0.4,0.3\n") == "r.csv:1: follower.mass_kg: expected low < high, got 0.4 >= 0.3");
  CHECK(parse("follower.mass_kg,abc,0.3\n") == "r.csv:1: expected low: a finite number, got 'abc'");
  CHECK(parse("follower.friction_coefficient,0.05,3\n").find("r.csv:1: follower.friction_coefficient: expected") == 0);
  CHECK(parse("\n# nothing\n") == "r.csv: expected at least one line key,low,high, got none");
  CHECK(parse("follower.mass_kg,0.3,0.4\nfollower.mass_kg,0.3,0.4\n") == "r.csv:2: expected each key once, got 'follower.mass_kg' again");
}
