// Bad input, table-driven: each case asserts the exact one-line message
// (the input, the expected range and unit, the value received).
#include <catch2/catch.hpp>

#include "tests/input_error_message.h"

#include <string>
#include <vector>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/input_error.h"

using namespace coscad;

namespace {

struct BadSet {
  const char* assignment;
  const char* message;
};

const std::vector<BadSet> kBadAssignments = {
    {"follower.mas_kg=0.3",
     "--set: follower.mas_kg: expected a known case key (did you mean follower.mass_kg?), got an unknown key"},
    {"gravity=9.81", "--set: gravity: expected a known case key (README, \"Case keys\"), got an unknown key"},
    {"follower.mass_kg=-0.3", "--set: follower.mass_kg: expected a number in (0, 1000] kg, got -0.3"},
    {"follower.mass_kg=0", "--set: follower.mass_kg: expected a number in (0, 1000] kg, got 0"},
    {"follower.stiffness_N_per_m=0",
     "--set: follower.stiffness_N_per_m: expected a number in (0, 1e+13] N/m, got 0"},
    {"spring.stiffness_N_per_m=-2.1e4",
     "--set: spring.stiffness_N_per_m: expected a number in (0, 1e+10] N/m, got -21000"},
    {"camshaft.torsional_stiffness_N_m_per_rad=0",
     "--set: camshaft.torsional_stiffness_N_m_per_rad: expected a number in (0, 1e+10] N m/rad, got 0"},
    {"speed_rpm=fast", "--set: speed_rpm: expected a number in (0, 100000] rpm, got the text 'fast'"},
    {"speed_rpm=nan", "--set: speed_rpm: expected a number in (0, 100000] rpm, got nan"},
    {"speed_rpm=inf", "--set: speed_rpm: expected a number in (0, 100000] rpm, got inf"},
    {"speed_rpm=", "--set: speed_rpm: expected a number in (0, 100000] rpm, got the text ''"},
    {"cycles=2.5", "--set: cycles: expected an integer in [1, 1000], got 2.5"},
    {"cycles=0", "--set: cycles: expected an integer in [1, 1000], got 0"},
    {"follower.damping_ratio=-0.1",
     "--set: follower.damping_ratio: expected a number in [0, 10] (dimensionless), got -0.1"},
    {"follower.friction_coefficient=3",
     "--set: follower.friction_coefficient: expected a number in [0, 2] (dimensionless), got 3"},
    {"program.motion=cubic",
     "--set: program.motion: expected one of parabolic simple_harmonic cycloidal modified_trapezoidal "
     "polynomial_345 polynomial_4567 modified_sine user_polynomial table, got 'cubic'"},
    {"spring.surge=maybe", "--set: spring.surge: expected true or false, got the text 'maybe'"},
    {"solver.method=euler", "--set: solver.method: expected one of rk4 rk45 cvode dop853, got 'euler'"},
    {"solver.rtol=0", "--set: solver.rtol: expected a number in (0, 0.1] (relative, rk45, dop853 and cvode), got 0"},
    {"solver.atol=-1e-9",
     "--set: solver.atol: expected a number in (0, 1] (absolute, every state in SI, rk45, dop853 and cvode), got -1e-09"},
    {"solver.cvode_method=gear", "--set: solver.cvode_method: expected one of bdf adams, got 'gear'"},
    {"solver.rk45_beta=0.3", "--set: solver.rk45_beta: expected a number in [0, 0.2] (dimensionless; rk45 step-size controller: 0.04 DOPRI5's PI, 0 the I controller of scipy and ode45), got 0.3"},
    {"lift_error.smoothing=-1",
     "--set: lift_error.smoothing: expected a number in [0, 1e+09] (dimensionless; default 35 simulated, 0 "
     "inspection), got -1"},
    {"lift_error.size_tolerance_m=-1e-5",
     "--set: lift_error.size_tolerance_m: expected a number in [0, 0.01] m, got -1e-05"},
    {"lift_error.waviness_sd_m=0", "--set: lift_error.waviness_sd_m: expected a number in (0, 0.001] m, got 0"},
    {"lift_error.mode=measured",
     "--set: lift_error.mode: expected one of none simulated inspection inspection_sampled inspection_like, got 'measured'"},
    {"lift_error.seed=1.5", "--set: lift_error.seed: expected an integer in [0, 9007199254740992], got 1.5"},
    {"analysis=static", "--set: analysis: expected one of dynamic kinematic, got 'static'"},
    {"solver.step_deg=0", "--set: solver.step_deg: expected a number in (0, 10] deg, got 0"},
    {"program.lift_m=0", "--set: program.lift_m: expected a number in (0, 1] m, got 0"},
    {"program.segment.2.end_deg=400",
     "--set: program.segment[2].end_deg: expected a number in (0, 360] deg, got 400"},
    {"program.segment.2.kind=hold",
     "--set: program.segment[2].kind: expected one of dwell rise return, got 'hold'"},
    {"program.segment.9.kind=rise", "--set: program.segment: expected segment numbers 1..6, got 9"},
    {"program.segment.2.colour=red",
     "--set: program.segment[2].colour: expected a segment field: kind, end_deg, motion, lift_m, "
     "polynomial_coefficients, table_file, table_smoothing, table_breaks_deg, work_load_N, got an unknown field"},
    {"program.polynomial_coefficients=0,1,x",
     "--set: program.polynomial_coefficients: expected an array of finite numbers (c0, c1, ... of s(u) = "
     "sum c_k u^k), got the text '0,1,x'"},
    {"noequals", "--set: expected key=value (for example speed_rpm=1900), got 'noequals'"},
};

struct BadFile {
  const char* text;
  const char* message;
};

const std::vector<BadFile> kBadFiles = {
    {"[follower]\nmass_kg = \"heavy\"\n",
     "case.toml:2: follower.mass_kg: expected a number in (0, 1000] kg, got the text 'heavy'"},
    {"[spring]\nstifness_N_per_m = 1\n",
     "case.toml:2: spring.stifness_N_per_m: expected a known case key (did you mean "
     "spring.stiffness_N_per_m?), got an unknown key"},
    {"[cam]\ndensity_kg_per_m3 = -7850\n",
     "case.toml:2: cam.density_kg_per_m3: expected a number in (0, 100000] kg/m^3, got -7850"},
    {"speed_rpm = true\n", "case.toml:1: speed_rpm: expected a number in (0, 100000] rpm, got the boolean true"},
    {"[spring]\nsurge = 1\n", "case.toml:2: spring.surge: expected true or false, got the number 1"},
    {"[[program.segment]]\nkind = \"hold\"\nend_deg = 360\n",
     "case.toml:2: program.segment[1].kind: expected one of dwell rise return, got 'hold'"},
    {"[program]\nsegment = 3\n",
     "case.toml:2: program.segment: expected [[program.segment]] tables, got a single value"},
    {"[program]\npolynomial_coefficients = [0, \"one\"]\n",
     "case.toml:2: program.polynomial_coefficients: expected an array of numbers, got an array with a "
     "non-numeric element"},
};

std::string message_of(const std::function<void()>& f) { return test::message_of(f, "(no error)"); }

}  // namespace

TEST_CASE("bad --set assignments give the exact message", "[input]") {
  for (const BadSet& b : kBadAssignments) {
    INFO(b.assignment);
    Case c;
    CHECK(message_of([&] { apply_assignment(c, b.assignment); }) == b.message);
  }
}

TEST_CASE("bad case files give the exact message with the line", "[input]") {
  for (const BadFile& b : kBadFiles) {
    INFO(b.text);
    Case c;
    CHECK(message_of([&] { load_case_text(c, b.text, "case.toml"); }) == b.message);
  }
}

TEST_CASE("TOML syntax errors and missing files and inconsistent programs are reported", "[input]") {
  Case c;
  CHECK_THAT(message_of([&] { load_case_text(c, "speed_rpm = = 3\n", "case.toml"); }),
             Catch::StartsWith("case.toml:1: expected valid TOML, got a syntax error: "));
  CHECK(message_of([&] { load_case_file(c, "/nonexistent/case.toml"); }) ==
        "case file '/nonexistent/case.toml': expected a readable TOML file, got no such readable file");
  Case uncovered;
  load_case_text(uncovered,
                 "[[program.segment]]\nkind = \"dwell\"\nend_deg = 30\n"
                 "[[program.segment]]\nkind = \"rise\"\nend_deg = 150\n"
                 "[[program.segment]]\nkind = \"return\"\nend_deg = 330\n",
                 "case.toml");
  CHECK(message_of([&] { simulate_case(uncovered); }) ==
        "program.segment: expected segments covering 0-360 deg (last end_deg = 360), got last end_deg = 330");
  Case coarse;
  apply_assignment(coarse, "solver.step_deg=0.7");
  CHECK(message_of([&] { simulate_case(coarse); }) ==
        "solver.step_deg: expected a step in (0, 10] deg that divides 360 deg, got 0.7");
  Case off_grid;
  apply_assignment(off_grid, "solver.step_deg=0.04");
  CHECK(message_of([&] { simulate_case(off_grid); }) ==
        "solver.output_step_deg: expected a whole multiple of solver.step_deg = 0.04 deg for rk4 (its outputs "
        "are its steps), got 0.1");
  Case interval;
  apply_assignment(interval, "lift_error.mode=simulated");
  apply_assignment(interval, "lift_error.interval_deg=7");
  CHECK(message_of([&] { simulate_case(interval); }) ==
        "lift_error.interval_deg: expected an interval in (0, 30] deg that divides 360 deg, got 7");
  Case no_file;
  apply_assignment(no_file, "lift_error.mode=inspection");
  CHECK(message_of([&] { simulate_case(no_file); }) ==
        "lift_error.file: expected the path of an inspection CSV for mode inspection, got none");
}

TEST_CASE("deeply nested keys and unknown tables are refused before any recursion", "[input]") {
  // fuzz/regressions: 24000 dotted names overflowed the stack (toml++ 3.3.0
  // parses them recursively, and so did the key walk).
  std::string deep = "a";
  for (int i = 1; i < 24000; ++i) deep += ".a";
  deep += " = 1\n";
  Case c;
  CHECK(message_of([&] { load_case_text(c, deep, "deep.toml"); }) ==
        "deep.toml:1: expected keys of at most 32 dotted names, got a longer chain of names");
  std::string header = "[a";
  for (int i = 1; i < 32000; ++i) header += ".a";
  header += "]\n";
  CHECK_THROWS_AS(load_case_text(c, header, "deep.toml"), InputError);
  CHECK(message_of([&] { load_case_text(c, "[folower]\n", "t.toml"); }) ==
        "t.toml:1: [folower]: expected a known table: cam, camshaft, follower, spring, program, lift_error, "
        "solver, got an unknown table");
  // toml++ 3.3.0 edge inputs (fuzz/regressions) end in InputError.
  CHECK_THROWS_AS(load_case_text(c, "[*\n", "t.toml"), InputError);
  CHECK_THROWS_AS(load_case_text(c, "a\xc3\xa9 = 1\n", "t.toml"), InputError);
  // Ordinary dotted keys and numbers are untouched.
  CHECK_NOTHROW(load_case_text(c, "follower.mass_kg = 0.3\n[program]\npolynomial_coefficients = [0.0, 0.5, 0.5]\n", "t.toml"));
}

TEST_CASE("a good case file sets every kind of key", "[input]") {
  Case c;
  load_case_text(c,
                 "speed_rpm = 1900\ncycles = 2\n[program]\nmotion = \"user_polynomial\"\n"
                 "polynomial_coefficients = [0, 0, 0, 10, -15, 6]\n"
                 "[[program.segment]]\nkind = \"rise\"\nend_deg = 180\n"
                 "[[program.segment]]\nkind = \"return\"\nend_deg = 360\nmotion = \"cycloidal\"\n"
                 "[spring]\nsurge = false\n",
                 "case.toml");
  CHECK(c.model.speed_rpm == 1900.0);
  CHECK(c.cycles == 2);
  REQUIRE(c.model.program.segments.size() == 2);
  CHECK(c.model.program.segments[1].motion == "cycloidal");
  CHECK_FALSE(c.model.spring.surge);
  CHECK(c.model.program.polynomial_coefficients.size() == 6);
}
