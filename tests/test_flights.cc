// Flights of the follower (engine/flights.h): each lift-off paired with its
// re-contact across the cycle wrap, and the facts of a jump a user reads
// from the trace.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

#include "engine/case_keys.h"
#include "engine/flights.h"
#include "engine/jump_speed.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "reference/cam_program.h"

using namespace coscad;

namespace {
SimulationResult run_at(const char* speed) {
  Case c;
  apply_assignment(c, std::string("speed_rpm=") + speed);
  return simulate_case(c);
}

std::size_t count(const SimulationResult& r, const char* kind) {
  std::size_t n = 0;
  for (const SolverEvent& e : r.events) n += e.kind == kind;
  return n;
}

// Angles read on the 0.1 degree output grid: one grid step, plus the
// rounding of a value quoted to 0.1 degree.
constexpr double kGridDeg = 0.15;
// Two drive angles of one flight, wrapped to [0, 360), against its duration:
// the events' times and angles come from the same located instants.
constexpr double kSameInstantDeg = 1e-9;
}  // namespace

TEST_CASE("basic cycloidal cam at 2200 rpm leaves the cam on the return", "[flights]") {
  const SimulationResult r = run_at("2200");
  REQUIRE(r.flights.size() == count(r, "lift_off"));
  REQUIRE(r.flights.size() >= 1);
  const auto& segments = r.resolved.model.program.segments;
  const Flight* longest = &r.flights.front();
  for (const Flight& f : r.flights) {
    CHECK(f.landed);
    CHECK_FALSE(f.wraps);
    CHECK(segments[f.lift_off_segment].kind == SegmentKind::return_);
    CHECK(f.recontact_time_s > f.lift_off_time_s);
    const double span = std::fmod(f.recontact_drive_angle_deg - f.lift_off_drive_angle_deg + 360.0, 360.0);
    CHECK(std::abs(span - f.duration_deg) < kSameInstantDeg);
    CHECK(f.recontact_velocity_m_per_s > 0.0);  // closing at re-contact
    CHECK(f.landing_force_max_N > 0.0);
    if (f.duration_s > longest->duration_s) longest = &f;
  }
  // The landing of the longest flight: the 388 N near 260.8 deg,
  // read from the trace by hand (to the newton quoted).
  CHECK(std::abs(longest->landing_force_max_N - 388.0) < 1.0);
  CHECK(std::abs(longest->landing_force_max_cam_angle_deg - 260.8) < kGridDeg);
  // It lasts several output steps, so the grid sees the gap open.
  CHECK(longest->separation_max_m > 0.0);
  CHECK(longest->separation_max_cam_angle_deg > longest->lift_off_cam_angle_deg);
  CHECK(longest->separation_max_cam_angle_deg < longest->recontact_cam_angle_deg);
}

TEST_CASE("at 2600 rpm the first re-contact closes the cycle's last flight", "[flights]") {
  const SimulationResult r = run_at("2600");
  const SolverEvent* first = nullptr;
  for (const SolverEvent& e : r.events) {
    if (e.kind != "friction_reversal" && (!first || e.time_s < first->time_s)) first = &e;
  }
  REQUIRE(first);
  REQUIRE(first->kind == "recontact");
  REQUIRE(r.flights.size() == count(r, "lift_off"));
  REQUIRE(count(r, "lift_off") == count(r, "recontact"));
  for (std::size_t i = 0; i + 1 < r.flights.size(); ++i) {
    CHECK(r.flights[i].lift_off_time_s < r.flights[i + 1].lift_off_time_s);
    CHECK_FALSE(r.flights[i].wraps);
  }
  const Flight& last = r.flights.back();
  CHECK(last.landed);
  CHECK(last.wraps);
  CHECK(last.recontact_cam_angle_deg == first->cam_angle_deg);
  CHECK(last.recontact_cam_angle_deg < last.lift_off_cam_angle_deg);
  const double period_s = 60.0 / 2600.0;
  CHECK(std::abs(last.recontact_time_s - (first->time_s + period_s)) < 1e-12);
  CHECK(std::abs(last.duration_deg - last.duration_s * 2600.0 * 6.0) < 1e-9);
}

TEST_CASE("no flight while the follower keeps contact", "[flights]") {
  const SimulationResult r = run_at("1500");
  CHECK(count(r, "lift_off") == 0);
  CHECK(r.flights.empty());
}

// The one definition of a jump (first_contact_loss, docs/model.md section
// 12, "The run jumps"): simple harmonic motion rings the follower off the
// cam on the dwell after the return (its acceleration steps to zero at the
// return's end, 330 deg) from about 1650 rpm, while the return itself keeps
// contact up to about 1900 rpm. At 1750 rpm the only lift-offs are on that
// dwell, so the rise and return criteria say no jump, and jump-speed used
// to say "no jump" when the solver located the lift-off but "jump" when
// only the grid showed it.
namespace {
SimulationResult simple_harmonic_at(const char* speed, const char* method) {
  Case c;
  apply_assignment(c, "program.motion=simple_harmonic");
  apply_assignment(c, std::string("speed_rpm=") + speed);
  apply_assignment(c, std::string("solver.method=") + method);
  return simulate_case(c);
}

SegmentKind kind_of(const SimulationResult& r, std::size_t segment) {
  return CamProgram(r.resolved.model.program).segments().at(segment).kind;
}
}  // namespace

TEST_CASE("a lift-off on a dwell alone: the run jumps, by located events and by the grid alike", "[flights][jump]") {
  std::optional<ContactLoss> by_method[2];
  const char* methods[] = {"rk4", "rk45"};  // events between RK4's steps; located by RK45
  for (int m = 0; m < 2; ++m) {
    INFO("solver " << methods[m]);
    const SimulationResult r = simple_harmonic_at("1750", methods[m]);
    // The case: lift-offs, all of them on a dwell; the criteria see none.
    REQUIRE(count(r, "lift_off") >= 1);
    for (const SolverEvent& e : r.events) {
      if (e.kind == "lift_off") CHECK(kind_of(r, e.segment) == SegmentKind::dwell);
    }
    CHECK_FALSE(r.criteria.jump_rise.value_or(false));
    CHECK_FALSE(r.criteria.jump_return.value_or(false));

    const std::optional<ContactLoss> loss = first_contact_loss(r);
    REQUIRE(loss);
    CHECK(loss->located);
    CHECK(kind_of(r, loss->segment) == SegmentKind::dwell);
    CHECK(loss->cam_angle_deg > 330.0);
    CHECK(loss->cam_angle_deg < 335.0);

    // The same run with its events ignored: the grid alone (the first
    // flight lasts about 0.7 deg, seven grid steps) gives the same verdict
    // on the same segment, within a grid step of the located lift-off.
    SimulationResult grid_only = r;
    grid_only.events.clear();
    const std::optional<ContactLoss> by_grid = first_contact_loss(grid_only);
    REQUIRE(by_grid);
    CHECK_FALSE(by_grid->located);
    CHECK(by_grid->segment == loss->segment);
    CHECK(by_grid->cam_angle_deg >= loss->cam_angle_deg);
    CHECK(by_grid->cam_angle_deg - loss->cam_angle_deg < kGridDeg);
    by_method[m] = loss;
  }
  REQUIRE(by_method[0]);
  REQUIRE(by_method[1]);
  CHECK(by_method[0]->segment == by_method[1]->segment);
  CHECK(std::abs(by_method[0]->cam_angle_deg - by_method[1]->cam_angle_deg) < kGridDeg);
}

TEST_CASE("below the ringing's onset the run keeps contact, by either solver", "[flights][jump]") {
  for (const char* method : {"rk4", "rk45"}) {
    INFO("solver " << method);
    const SimulationResult r = simple_harmonic_at("1600", method);
    CHECK(count(r, "lift_off") == 0);
    CHECK_FALSE(first_contact_loss(r));
  }
}

TEST_CASE("jump-speed names the segment kind of a whole-cam table's found segments", "[flights][jump]") {
  // No segments are given: CamProgram finds them in the table (dwell 0-60,
  // rise, return from the nose at 180, dwell from 300), so the kind must
  // come from the run's program. The case still carries the basic data's
  // D-R-D-R-D list (not given, not used), whose third segment is a dwell.
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv");
  REQUIRE_FALSE(c.program_segments_given);
  const JumpOnset j = find_jump_onset(c, 5.0);
  REQUIRE(j.found);
  const Setup setup = resolve(c);
  const CamProgram& program = *setup.program;
  REQUIRE(program.segments().size() == 4);
  REQUIRE(j.segment < program.segments().size());
  CHECK(j.segment == 2);
  CHECK(j.segment_kind == segment_kind_name(program.segments()[j.segment].kind));
  // It lifts off after the nose (180 deg), where the return decelerates.
  CHECK(j.segment_kind == std::string("return"));
  CHECK(j.lift_off_deg > 180.0);
  CHECK(j.lift_off_deg < 300.0);
  CHECK(j.onset_rpm - j.no_jump_rpm <= 5.0);
}
