#include "cli/commands.h"

#include <cstdio>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "engine/case_file.h"
#include "engine/distributed.h"
#include "engine/flights.h"
#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/jump_speed.h"
#include "engine/sweep.h"
#include "engine/montecarlo.h"
#include "engine/output_file.h"
#include "engine/run.h"
#include "engine/trace_csv.h"
#include "validation/studies.h"
#include "reference/input_error.h"
#include "reference/random_normal.h"

namespace coscad::cli {
namespace {

Case load_case(const CommonOptions& o) {
  Case c;
  if (!o.case_file.empty()) load_case_file(c, o.case_file);
  for (const std::string& a : o.assignments) apply_assignment(c, a);
  return c;
}

void print_summary(const nlohmann::json& j, const std::string& prefix = "") {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "case") continue;
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      print_summary(*it, name);
    } else if (it->is_number_float()) {
      fmt::print("{:<48} {:.6g}\n", name, it->get<double>());
    } else {
      fmt::print("{:<48} {}\n", name, it->dump());
    }
  }
}

// One line of simulate's text output about r.flights[index], e.g. "flight 2:
// lift-off on the return at cam 242.04 deg (drive 242.11 deg), ...".
std::string flight_text(const SimulationResult& r, std::size_t index) {
  const Flight& f = r.flights[index];
  const auto& segments = r.resolved.model.program.segments;
  std::string s = fmt::format("flight {}: lift-off on the {} at cam {:.2f} deg (drive {:.2f} deg)", index + 1,
                              segment_kind_name(segments[f.lift_off_segment].kind), f.lift_off_cam_angle_deg,
                              f.lift_off_drive_angle_deg);
  if (!f.landed) return s + ", no re-contact in the reported cycle";
  return s + fmt::format(", re-contact at cam {:.2f} deg (drive {:.2f} deg){}: {:.2f} deg, {:.3g} ms in the air, "
                         "separation up to {:.1f} um at {:.1f} deg, closing at {:.3g} m/s, "
                         "largest landing force {:.4g} N at {:.1f} deg",
                         f.recontact_cam_angle_deg, f.recontact_drive_angle_deg,
                         f.wraps ? " of the next cycle" : "", f.duration_deg, f.duration_s * 1e3,
                         f.separation_max_m * 1e6, f.separation_max_cam_angle_deg, f.recontact_velocity_m_per_s,
                         f.landing_force_max_N, f.landing_force_max_cam_angle_deg);
}

}  // namespace

int run_theory(const CommonOptions& o) {
  const TheoryResult r = theory_case(load_case(o));
  const nlohmann::json j = theory_to_json(r);
  if (!o.json.empty()) write_output(o.json, j.dump(2) + "\n");
  if (o.json != "-") print_summary(j);
  return 0;
}

int run_simulate(const CommonOptions& o) {
  const Case c = load_case(o);
  const std::string warning = rk4_stability_warning(c);
  if (!warning.empty()) fmt::print(stderr, "coscad: warning: {}\n", warning);
  const SimulationResult r = simulate_case(c);
  nlohmann::json j = simulation_to_json(r, !o.no_timing);
  if (o.repeat > 1) {
    // Timing runs: each must give the first's results (determinism), and
    // their wall times are recorded; the first run's are the outputs.
    const std::string first = simulation_to_json(r, false).dump();
    nlohmann::json times = nlohmann::json::array({r.wall_time_s});
    for (std::size_t k = 1; k < o.repeat; ++k) {
      const SimulationResult again = simulate_case(c);
      if (simulation_to_json(again, false).dump() != first) {
        throw std::runtime_error("simulate --repeat: run " + std::to_string(k + 1) +
                                 " differs from the first (the same case must give the same bits)");
      }
      times.push_back(again.wall_time_s);
    }
    if (!o.no_timing) j["solver"]["wall_time_repeats_s"] = times;
  }
  // Everything is computed before anything is written.
  const std::string json_text = j.dump(2) + "\n";
  const std::string csv_text = o.csv.empty() ? "" : trace_csv(r);
  if (!o.csv.empty()) write_output(o.csv, csv_text);
  if (!o.json.empty()) write_output(o.json, json_text);
  if (o.json != "-") {
    print_summary(nlohmann::json{{"criteria", j["criteria"]}});
    for (std::size_t i = 0; i < r.flights.size(); ++i) fmt::print("{}\n", flight_text(r, i));
  }
  return 0;
}

int run_montecarlo_command(const MonteCarloCliOptions& o) {
  const Case c = load_case(o.common);
  const bool root = distribution().rank == 0;  // an MPI run reports once
  const bool terminal = root && ::isatty(STDERR_FILENO) != 0;
  MonteCarloOptions mo{o.samples, o.seed, o.threads, {}};
  if (terminal) {
    mo.progress = [](std::size_t done, std::size_t total) {
      fmt::print(stderr, "\rrealisations {}/{}{}", done, total, done == total ? "\n" : "");
    };
  }
  const nlohmann::json j = run_montecarlo(c, mo);
  if (!o.common.json.empty()) write_output(o.common.json, j.dump(2) + "\n");
  if (o.common.json != "-" && root) print_summary(nlohmann::json{{"criteria", j["criteria"]}});
  return 0;
}

int run_lift_error(const LiftErrorCliOptions& o) {
  const Case base = load_case(o.common);
  if (base.lift_error.mode != "simulated" && base.lift_error.mode != "inspection_sampled") {
    throw_input_error("lift_error.mode", "simulated or inspection_sampled for lift-error", "'" + base.lift_error.mode + "'");
  }
  std::vector<DiscreteLiftError> columns;
  for (std::size_t i = 0; i < o.realisations; ++i) {
    Case c = base;
    // One realisation keeps the case's own seed; several derive theirs as
    // montecarlo does.
    if (o.realisations > 1) c.lift_error.spec.seed = realisation_seed(base.lift_error.spec.seed, i);
    columns.push_back(build_excitation(c).knots);
  }
  const nlohmann::json cj = case_to_json(base);
  std::string out = "# Lift-error realisations written by coscad lift-error " COSCAD_VERSION "\n";
  out += "# mode " + base.lift_error.mode + ", seed " + std::to_string(base.lift_error.spec.seed) + ", " +
         std::to_string(o.realisations) + " realisation(s); case lift_error = " + cj["lift_error"].dump() + "\n";
  out += "# program motion " + base.model.program.motion + "; columns: cam angle (deg), lift error (m) per realisation\n";
  out += "cam_angle_deg";
  for (std::size_t i = 0; i < columns.size(); ++i) out += ",lift_error_m_" + std::to_string(i + 1);
  out += "\n";
  for (std::size_t k = 0; k < columns[0].angle_rad.size(); ++k) {
    out += format_number(std::round(columns[0].angle_rad[k] * 180.0 / std::numbers::pi * 1e9) / 1e9);
    for (const DiscreteLiftError& e : columns) out += "," + format_number(e.error_m[k]);
    out += "\n";
  }
  write_output(o.common.csv, out);
  return 0;
}

int run_study_command(const StudyCliOptions& o) {
  const nlohmann::json j = run_study(o.name, load_case(o.common), o.samples);
  if (!o.common.json.empty()) write_output(o.common.json, j.dump(2) + "\n");
  if (o.common.json != "-") fmt::print("{}\n", j.dump(2));
  return 0;
}

int run_jump_speed(const JumpSpeedCliOptions& o) {
  const Case c = load_case(o.common);
  const nlohmann::json j = jump_onset_to_json(find_jump_onset(c, o.resolution_rpm));
  if (!o.common.json.empty()) write_output(o.common.json, j.dump(2) + "\n");
  if (o.common.json != "-") print_summary(j);
  return 0;
}

int run_sweep_command(const SweepCliOptions& o) {
  const std::size_t eq = o.assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw_input_error("sweep", "KEY=V1,V2,... (for example speed_rpm=1500,1700,1900)", "'" + o.assignment + "'");
  }
  SweepOptions so;
  so.key = o.assignment.substr(0, eq);
  std::stringstream ss(o.assignment.substr(eq + 1));
  for (std::string v; std::getline(ss, v, ',');) so.values.push_back(v);
  so.samples = o.samples;
  so.seed = o.seed;
  so.threads = o.threads;
  const nlohmann::json j = run_sweep(load_case(o.common), so);
  if (!o.common.json.empty()) write_output(o.common.json, j.dump(2) + "\n");
  if (o.common.json != "-" && distribution().rank == 0) {
    for (const nlohmann::json& p : j["points"]) {
      fmt::print("\n{} = {}\n", so.key, p["value"].get<std::string>());
      print_summary(p["criteria"]);
    }
  }
  return 0;
}

int run_keys() {
  fmt::print("| key | expected | thesis symbol |\n|---|---|---|\n");
  for (const CaseKeyInfo& k : case_key_info()) {
    fmt::print("| `{}` | {} | {} |\n", k.key, k.description, k.symbol);
  }
  for (const CaseKeyInfo& k : segment_key_info()) {
    fmt::print("| `{}` | {} | {} |\n", k.key, k.description, k.symbol);
  }
  return 0;
}

}  // namespace coscad::cli
