// Flights of the follower (engine/flights.h): each lift-off paired with its
// re-contact across the cycle wrap, and the facts of a jump a user reads
// from the trace.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/case_keys.h"
#include "engine/flights.h"
#include "engine/run.h"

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
    CHECK(segments[f.lift_off_segment].kind == SegmentKind::fall);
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
