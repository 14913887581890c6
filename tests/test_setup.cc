// One resolution step (engine/setup.h): a Case filled by hand in C++ is
// checked exactly as a case file or --set is, with the same message (less
// the source prefix), and each lift table is fitted once per run.
#include <catch2/catch.hpp>

#include "tests/input_error_message.h"

#include <functional>
#include <string>
#include <vector>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/montecarlo.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "reference/cam_follower_system.h"
#include "reference/input_error.h"
#include "reference/lift_table.h"

using namespace coscad;

namespace {

using test::message_of;

// The CLI's message for a --set assignment, without its "--set: " source.
std::string cli_message(const std::string& assignment) {
  const std::string m = message_of([&] {
    Case c;
    apply_assignment(c, assignment);
    check_case(c);
  });
  const std::string prefix = "--set: ";
  return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
}

std::string resolve_message(const Case& c) {
  return message_of([&] { (void)resolve(c); });
}

const std::string kValveTable = std::string(COSCAD_DATA_DIR) + "/cases/valve_cam_0p5deg.csv";

}  // namespace

TEST_CASE("a Case filled in C++ gets the CLI's message for each bad value", "[setup][input]") {
  struct Bad {
    const char* assignment;
    std::function<void(Case&)> fill;
  };
  const std::vector<Bad> bad = {
      {"speed_rpm=-100", [](Case& c) { c.model.speed_rpm = -100; }},
      {"follower.mass_kg=-1", [](Case& c) { c.model.follower.mass_kg = -1; }},
      {"cycles=0", [](Case& c) { c.cycles = 0; }},
      {"spring.damping_ratio=nan", [](Case& c) { c.model.spring.damping_ratio = std::nan(""); }},
      {"cam.offset_m=11", [](Case& c) { c.model.cam.offset_m = 11; }},
      {"lift_error.column=0", [](Case& c) { c.lift_error.column = 0; }},
      {"program.segment.2.end_deg=400", [](Case& c) { c.model.program.segments[1].end_deg = 400; }},
      {"solver.method=rk45", [](Case& c) {  // with rtol below what RK45 accepts
         c.solver.method = SolverMethod::rk45;
         c.solver.rtol = 1e-17;
       }},
  };
  for (const Bad& b : bad) {
    INFO(b.assignment);
    Case c;
    b.fill(c);
    const std::string got = resolve_message(c);
    CHECK(got != "(no InputError)");
    if (std::string(b.assignment) == "solver.method=rk45") {
      Case cli;
      apply_assignment(cli, "solver.method=rk45");
      apply_assignment(cli, "solver.rtol=1e-17");
      CHECK(got == resolve_message(cli));
      CHECK(got.rfind("solver.rtol: expected a number in [2.220446049250313e-14, 0.1) for solver.method = rk45", 0) == 0);
    } else {
      CHECK(got == cli_message(b.assignment));
    }
  }
}

TEST_CASE("closed choices are parsed by the registry with the CLI's message", "[setup][input]") {
  CHECK(parse_solver_method("dop853") == SolverMethod::dop853);
  CHECK(to_string(SolverMethod::cvode) == "cvode");
  CHECK(message_of([] { (void)parse_solver_method("rk5"); }) == cli_message("solver.method=rk5"));
  CHECK(message_of([] { (void)parse_lift_error_mode("simulatd"); }) == cli_message("lift_error.mode=simulatd"));
  CHECK(message_of([] { (void)parse_analysis("static"); }) == cli_message("analysis=static"));
  CHECK(message_of([] { (void)parse_cvode_method("gear"); }) == cli_message("solver.cvode_method=gear"));
  // An enum value outside the enum (a cast) is refused, not run as CVODE.
  Case c;
  c.solver.method = static_cast<SolverMethod>(17);
  CHECK(resolve_message(c).rfind("solver.method: expected one of rk4 rk45 cvode dop853, got '(not a valid value: 17)'",
                                 0) == 0);
}

TEST_CASE("a whole-cam table with an empty segment list is refused as the case file refuses it", "[setup][table]") {
  Case file;
  const std::string toml = "[program]\nmotion = \"table\"\ntable_file = \"" + kValveTable + "\"\nsegment = []\n";
  const std::string from_file = message_of([&] {
    load_case_text(file, toml, "case.toml");
    (void)resolve(file);
  });
  Case c;
  c.model.program.motion = "table";
  c.files.program_table = kValveTable;
  c.model.program.segments.clear();
  c.program_segments_given = true;
  CHECK(resolve_message(c) == from_file);
  CHECK(from_file == "program.segment: expected at least one segment covering 0-360 deg, got none");
  // Without given segments, the table's own are found.
  c.program_segments_given = false;
  CHECK(resolve(c).program->segments().size() == 4);
}

TEST_CASE("each lift table is fitted once per simulate and not again per realisation", "[setup][table][work]") {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, "program.table_file=" + kValveTable);
  apply_assignment(c, "cycles=1");
  apply_assignment(c, "solver.method=rk45");
  apply_assignment(c, "solver.output_step_deg=1");
  // The fits one program of this case makes.
  const std::size_t before_program = table_fit_count();
  (void)resolve(c);
  const std::size_t per_program = table_fit_count() - before_program;
  REQUIRE(per_program >= 1);

  const std::size_t before = table_fit_count();
  const SimulationResult r = simulate_case(c);
  CHECK(table_fit_count() - before == per_program);
  CHECK(r.table_fits.size() == per_program);

  // Monte Carlo: the program is built once for every realisation.
  apply_assignment(c, "lift_error.mode=simulated");
  apply_assignment(c, "lift_error.reference_motion=cycloidal");
  const std::size_t before_mc = table_fit_count();
  const auto samples = montecarlo_samples(c, MonteCarloOptions{3, 7, 1, {}, false});
  CHECK(samples.size() == 3);
  CHECK(table_fit_count() - before_mc == per_program);
}

TEST_CASE("resolve reads the work-load table into the model, not into the case", "[setup]") {
  Case c;
  apply_assignment(c, std::string("follower.work_load_file=") + COSCAD_DATA_DIR + "/../tests/data/work_load_two_rows.csv");
  const Setup s = resolve(c);
  CHECK(s.resolved.model.follower.work_load_table_deg.empty());
  REQUIRE(s.system->parameters().follower.work_load_table_deg.size() == 2);
  CHECK(s.system->parameters().follower.work_load_table_N[1] == 30.0);
}
