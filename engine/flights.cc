#include "engine/flights.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/run.h"
#include "reference/lift.h"

namespace coscad {

std::optional<ContactLoss> first_contact_loss(const SimulationResult& r) {
  const SolverEvent* lift_off = nullptr;
  bool recontact = false;
  for (const SolverEvent& e : r.events) {
    if (e.kind == "lift_off" && (!lift_off || e.time_s < lift_off->time_s)) lift_off = &e;
    recontact = recontact || e.kind == "recontact";
  }
  if (lift_off) return ContactLoss{lift_off->segment, lift_off->cam_angle_deg, true};
  const double deg = 180.0 / std::numbers::pi;
  for (const SystemSample& s : r.cycle) {
    if (s.vertical_force_N <= 0.0) return ContactLoss{s.segment, wrap_angle(s.cam_angle_rad) * deg, false};
  }
  if (recontact && !r.cycle.empty()) {
    return ContactLoss{r.cycle.front().segment, wrap_angle(r.cycle.front().cam_angle_rad) * deg, false};
  }
  return std::nullopt;
}

std::vector<Flight> find_flights(const SimulationResult& r) {
  std::vector<Flight> flights;
  const std::size_t n = r.cycle.size();
  if (r.state_size == 0 || n == 0) return flights;
  const double deg = 180.0 / std::numbers::pi;
  const double omega = r.derived.omega_rad_per_s;
  const double period = 2.0 * std::numbers::pi / omega;

  std::vector<SolverEvent> contact;
  for (const SolverEvent& e : r.events) {
    if (e.kind == "lift_off" || e.kind == "recontact") contact.push_back(e);
  }
  std::stable_sort(contact.begin(), contact.end(),
                   [](const SolverEvent& a, const SolverEvent& b) { return a.time_s < b.time_s; });
  // A re-contact before the first lift-off ends the cycle's last flight.
  bool wrapped = false;
  if (!contact.empty() && contact.front().kind == "recontact") {
    SolverEvent first = contact.front();
    first.time_s += period;
    contact.erase(contact.begin());
    contact.push_back(first);
    wrapped = true;
  }
  for (std::size_t i = 0; i < contact.size(); ++i) {
    const SolverEvent& lo = contact[i];
    if (lo.kind != "lift_off") continue;
    Flight f{lo.time_s, lo.cam_angle_deg, lo.drive_angle_deg, lo.segment};
    if (i + 1 < contact.size() && contact[i + 1].kind == "recontact") {
      const SolverEvent& rc = contact[i + 1];
      f.landed = true;
      f.recontact_time_s = rc.time_s;
      f.recontact_cam_angle_deg = rc.cam_angle_deg;
      f.recontact_drive_angle_deg = rc.drive_angle_deg;
      f.recontact_segment = rc.segment;
      f.wraps = wrapped && i + 2 == contact.size();
      f.duration_s = rc.time_s - lo.time_s;
      f.duration_deg = omega * f.duration_s * deg;
      f.recontact_velocity_m_per_s = rc.closing_velocity_m_per_s;
    }
    flights.push_back(f);
  }

  // The output grid over two cycles, the second a period later, so that a
  // flight or landing across the wrap reads the cycle's start.
  const double t0 = r.cycle.front().time_s;
  auto time_at = [&](std::size_t k) { return r.cycle[k % n].time_s + (k >= n ? period : 0.0); };
  auto first_at_or_after = [&](double t) {
    const double f = std::ceil((t - t0) / period * static_cast<double>(n) - 1e-9);
    return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(2 * n)));
  };
  for (std::size_t i = 0; i < flights.size(); ++i) {
    Flight& f = flights[i];
    if (!f.landed) continue;
    for (std::size_t k = first_at_or_after(f.lift_off_time_s); k < 2 * n && time_at(k) <= f.recontact_time_s; ++k) {
      const SystemSample& s = r.cycle[k % n];
      const double* x = &r.states[(k % n) * r.state_size];
      const double c = std::cos(s.pressure_angle_rad);
      const double gap = (x[2] - s.lift_m - x[1]) - r.derived.preload_N / (s.contact_stiffness_N_per_m * c * c);
      if (gap > f.separation_max_m) {
        f.separation_max_m = gap;
        f.separation_max_cam_angle_deg = wrap_angle(s.cam_angle_rad) * deg;
      }
    }
    double end = f.recontact_time_s + kLandingWindowDeg / deg / omega;
    if (i + 1 < flights.size()) end = std::min(end, flights[i + 1].lift_off_time_s);
    else if (!flights.empty()) end = std::min(end, flights.front().lift_off_time_s + period);
    for (std::size_t k = first_at_or_after(f.recontact_time_s); k < 2 * n && time_at(k) <= end; ++k) {
      const SystemSample& s = r.cycle[k % n];
      if (s.contact_force_N > f.landing_force_max_N) {
        f.landing_force_max_N = s.contact_force_N;
        f.landing_force_max_cam_angle_deg = wrap_angle(s.cam_angle_rad) * deg;
      }
    }
  }
  return flights;
}

}  // namespace coscad
