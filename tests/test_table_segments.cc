// The segments of a table cam as the outputs name them: found in a
// whole-cam table or given (program.segments_source, the JSON echo that
// reads back as the same run), the found kinds in the trace, the events and
// the flights, and the warnings for a table whose rows move where its
// rest-to-rest fit holds it at rest (docs/lift-tables.md, "Segment ends").
#include <catch2/catch.hpp>

#include "tests/input_error_message.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/api.h"
#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "engine/trace_csv.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"

using namespace coscad;

namespace {

const std::string kData = COSCAD_DATA_DIR;
const std::string kValveTable = kData + "/cases/valve_cam_0p5deg.csv";

using test::message_of;

Case valve_case(double speed_rpm) {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, "program.table_file=" + kValveTable);
  apply_assignment(c, "speed_rpm=" + std::to_string(speed_rpm));
  return c;
}

// s(u) of the 4-5-6-7 polynomial (the mixed program's table return).
double poly4567(double u) { return u * u * u * u * (35.0 - 84.0 * u + 70.0 * u * u - 20.0 * u * u * u); }

// The mixed program (data/cases/mixed_program.toml) with its 250-340 deg
// return table replaced by one whose law started `early_deg` before 250:
// the rows meet the program's level at 250 deg but are moving there.
std::string moving_return_case(double early_deg, const std::string& dir) {
  const std::string table = dir + "/coscad_moving_return_" + std::to_string(static_cast<int>(early_deg)) + ".csv";
  std::ofstream t(table);
  t << "cam_angle_deg,lift_mm\n";
  const double start = 250.0 - early_deg, beta = 340.0 - start;
  const double at250 = poly4567((250.0 - start) / beta);
  for (int k = 0; k <= 180; ++k) {
    const double theta = 250.0 + 0.5 * k;
    char row[64];
    std::snprintf(row, sizeof row, "%.1f,%.3f\n", theta, 12.7 * (1.0 - poly4567((theta - start) / beta)) / (1.0 - at250));
    t << row;
  }
  return table;
}

Case mixed_with_return_table(const std::string& table) {
  Case c;
  load_case_file(c, kData + "/cases/mixed_program.toml");
  apply_assignment(c, "program.segment.5.table_file=" + table);
  return c;
}

// Replaces the case's segments by `segs` (kind, end_deg), as a case file's
// list does.
void give_segments(Case& c, const std::vector<std::pair<std::string, double>>& segs) {
  c.model.program.segments.clear();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    apply_assignment(c, "program.segment." + std::to_string(i + 1) + ".kind=" + segs[i].first);
    apply_assignment(c, "program.segment." + std::to_string(i + 1) + ".end_deg=" + std::to_string(segs[i].second));
  }
}

std::vector<std::string> rest_warnings(const std::vector<std::string>& warnings) {
  std::vector<std::string> v;
  for (const std::string& w : warnings) {
    if (w.find("where its fit is held at rest") != std::string::npos) v.push_back(w);
  }
  return v;
}

}  // namespace

TEST_CASE("the echo of a run with found segments lists them and reads back as the same run", "[table][segments]") {
  Case c = valve_case(1500.0);
  apply_assignment(c, "cycles=1");
  apply_assignment(c, "solver.method=rk45");
  const SimulationResult r = simulate_case(c);
  const nlohmann::json echo = simulation_to_json(r, false)["case"];
  CHECK(echo["program"]["segments_source"] == "found");
  // The segments the run used, kind and end only: the valve cam's base
  // circle, opening ramp and flank, nose, and the mirror images (the found
  // dwell ends where the ramp has risen by three roundings, 3 um).
  const nlohmann::json& listed = echo["program"]["segment"];
  REQUIRE(listed.size() == r.program->segment_specs().size());
  REQUIRE(listed.size() == 4);
  const std::vector<std::string> kinds{"dwell", "rise", "return", "dwell"};
  for (std::size_t i = 0; i < listed.size(); ++i) {
    CHECK(listed[i]["kind"] == kinds[i]);
    CHECK(listed[i]["end_deg"].get<double>() == r.program->segment_specs()[i].end_deg);
    CHECK(listed[i].size() == 2);
  }
  CHECK(listed[1]["end_deg"].get<double>() == 180.0);  // the nose, where the symmetric cam turns

  Case back;
  apply_case_json(back, echo, "echo");
  const SimulationResult again = simulate_case(back);
  CHECK(simulation_to_json(again, false) == simulation_to_json(r, false));
  CHECK(trace_csv(again) == trace_csv(r));

  // Listed segments that are not the found ones are refused, naming both.
  nlohmann::json edited = echo;
  edited["program"]["segment"][1]["end_deg"] = 181.0;
  Case wrong;
  apply_case_json(wrong, edited, "echo");
  const std::string m = message_of([&] { (void)resolve(wrong); });
  CHECK(m.find("program.segment: expected the segments found in the table") == 0);
  CHECK(m.find("rise to 180,") != std::string::npos);
  CHECK(m.find("got dwell to 63, rise to 181,") != std::string::npos);
}

TEST_CASE("program.segments_source is checked against the program", "[table][segments][input]") {
  Case law;
  apply_assignment(law, "program.segments_source=found");
  CHECK(message_of([&] { check_case(law); }).find("program.segments_source: expected 'found' only for a whole-cam") ==
        0);
  Case table = valve_case(1500.0);
  apply_assignment(table, "program.segments_source=given");
  CHECK(message_of([&] { check_case(table); }) ==
        "program.segments_source: expected segments listed in program.segment for 'given' (a whole-cam table "
        "without them finds its own), got 'given' with no program.segment");
  CHECK(message_of([&] { apply_assignment(table, "program.segments_source=listed"); })
            .find("--set: program.segments_source: expected one of given found") == 0);
  // A law program's run echoes given, with the default's five segments.
  Case one_cycle;
  apply_assignment(one_cycle, "cycles=1");
  const nlohmann::json echo = simulation_to_json(simulate_case(one_cycle), false)["case"];
  CHECK(echo["program"]["segments_source"] == "given");
  CHECK(echo["program"]["segment"].size() == 5);
}

TEST_CASE("found segments name the trace rows, the events and the flights as the given ones do", "[table][segments]") {
  // Just above the valve cam's jump speed (about 1937 rpm) the follower
  // leaves the cam where the flank decelerates it before the nose (about
  // 153 deg) and after it (about 205 deg). Found segments (dwell to 63,
  // rise to 180, return to 297) and the true ones given (60, 180, 300)
  // must name the same kinds where they agree, each its own boundaries
  // where they do not.
  Case found = valve_case(1960.0);
  Case given = valve_case(1960.0);
  const std::vector<std::pair<std::string, double>> truth{{"dwell", 60.0}, {"rise", 180.0}, {"return", 300.0},
                                                          {"dwell", 360.0}};
  give_segments(given, truth);
  const SimulationResult rf = simulate_case(found);
  const SimulationResult rg = simulate_case(given);
  REQUIRE(rf.program->segment_specs().size() == 4);
  const auto& fs = rf.program->segment_specs();
  CHECK(fs[0].end_deg > 60.0);
  CHECK(fs[0].end_deg < 66.0);
  CHECK(fs[1].end_deg == 180.0);
  CHECK(fs[2].end_deg > 294.0);
  CHECK(fs[2].end_deg < 300.0);

  // The trace's segment column follows each run's own boundaries (a row at
  // a boundary belongs to the segment that ends there).
  for (const SimulationResult* r : {&rf, &rg}) {
    const TraceColumns t = trace_columns(*r);
    const double* angle = t.column(1);
    const auto& specs = r->program->segment_specs();
    for (std::size_t row = 0; row < t.rows; ++row) {
      std::size_t k = 0;
      while (k + 1 < specs.size() && angle[row] > specs[k].end_deg + 1e-9) ++k;
      INFO("cam angle " << angle[row]);
      CHECK(t.segment_kinds[t.segment_codes[row]] == segment_kind_name(specs[k].kind));
    }
  }
  // The flights: every lift-off names the segment of its own program at
  // its angle; the first is on the rise in both runs, within 2 deg (the
  // periodic fit and the rest-to-rest fits of the given stretches are two
  // curves through the same rows, and 1.2 % above the onset the lift-off
  // angle moves by degrees per percent of speed; measured 1.07 deg).
  for (const SimulationResult* r : {&rf, &rg}) {
    REQUIRE(!r->flights.empty());
    for (const Flight& f : r->flights) {
      CHECK(f.lift_off_segment == r->program->segment_index(f.lift_off_cam_angle_deg * std::numbers::pi / 180.0));
    }
  }
  const Flight& ff = rf.flights.front();
  const Flight& fg = rg.flights.front();
  CHECK(rf.program->segments()[ff.lift_off_segment].kind == SegmentKind::rise);
  CHECK(rg.program->segments()[fg.lift_off_segment].kind == SegmentKind::rise);
  CHECK(std::abs(ff.lift_off_cam_angle_deg - fg.lift_off_cam_angle_deg) < 2.0);
  // The events per segment carry the found kinds, and count the flights.
  const nlohmann::json jf = simulation_to_json(rf, false);
  REQUIRE(jf["events"]["per_segment"].size() == 4);
  int lift_offs = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(jf["events"]["per_segment"][i]["kind"] == truth[i].first);
    lift_offs += jf["events"]["per_segment"][i]["lift_offs"].get<int>();
  }
  CHECK(lift_offs == static_cast<int>(rf.flights.size()));
}

TEST_CASE("a table whose rows move where its fit is held at rest is warned about", "[table][segments]") {
  const std::string dir = std::filesystem::temp_directory_path().string();
  // The shipped rows (a 4-5-6-7 return from rest, 1 um): no warning.
  CHECK(rest_warnings(resolve(mixed_with_return_table(kData + "/cases/mixed_program_return.csv")).program->warnings())
            .empty());
  // The same law started 10 deg before the segment: the rows move at 250 deg
  // (velocity -7.5e-4 m/rad, 9 % of the segment's travel / beta).
  {
    const std::vector<std::string> w =
        rest_warnings(resolve(mixed_with_return_table(moving_return_case(10.0, dir))).program->warnings());
    REQUIRE(w.size() == 1);
    CHECK(w[0].find("moves at 250 deg, the start of program.segment[5] (velocity -0.000") != std::string::npos);
    CHECK(w[0].find("from its rows") != std::string::npos);
  }
  // 5 deg early: 1.7 % of the unit in velocity, still warned.
  CHECK(rest_warnings(resolve(mixed_with_return_table(moving_return_case(5.0, dir))).program->warnings()).size() == 1);

  // A whole-cam table with given segments: each stretch of motion between
  // dwells is fitted from rest to rest. Cut at the valve cam's true ends
  // (60 and 300 deg, where its ramps start from rest) nothing is warned;
  // cut 3 deg into the ramps, both ends are.
  for (const double cut : {60.0, 63.0}) {
    Case c = valve_case(1500.0);
    const std::vector<std::pair<std::string, double>> segs{{"dwell", cut}, {"rise", 180.0}, {"return", 360.0 - cut},
                                                           {"dwell", 360.0}};
    give_segments(c, segs);
    const std::vector<std::string> w = rest_warnings(resolve(c).program->warnings());
    INFO("cut at " << cut << " deg");
    if (cut == 60.0) {
      CHECK(w.empty());
    } else {
      REQUIRE(w.size() == 2);
      CHECK(w[0].find("moves at 63 deg, the start of program.segment[2]") != std::string::npos);
      CHECK(w[1].find("moves at 297 deg, the end of program.segment[3]") != std::string::npos);
      CHECK(w[0].find("in the table's periodic fit") != std::string::npos);
    }
  }
}
