#include "cli/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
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
#include "engine/lift_error_csv.h"
#include "engine/sweep.h"
#include "engine/montecarlo.h"
#include "engine/output_file.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/trace_csv.h"
#include "reference/cam_geometry.h"
#include "validation/studies.h"
#include "reference/input_error.h"
#include "reports/profile_writer.h"
#include "reports/run_plots.h"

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

// One line per lift table (what its fit used, how far it departs) on
// stdout, the program's continuity warnings on stderr.
void print_program_reports(const std::vector<TableFitSummary>& fits, const std::vector<std::string>& warnings,
                           bool to_stdout) {
  for (const std::string& w : warnings) fmt::print(stderr, "coscad: warning: {}\n", w);
  if (!to_stdout) return;
  for (const TableFitSummary& f : fits) {
    // Rows as read and points of the fit: a whole-cam table's 360 row is its 0 row.
    const std::string rows = f.rows == f.points
                                 ? fmt::format("{} rows", f.rows)
                                 : fmt::format("{} rows, {} points (the 360 row is the 0 row)", f.rows, f.points);
    const std::string sm_source = !f.smoothing_default          ? "given"
                                  : f.smoothing_per_point == 1.0 ? "default, the number of points"
                                                                 : fmt::format("default, {:g} times the number of points",
                                                                               f.smoothing_per_point);
    fmt::print("lift table {} {:g}-{:g} deg: {}, rounding {:.3g} m ({}), dy = {:.3g} m, SM = {:.6g} ({}); "
               "fit departs from the table by max {:.3g} m, RMS {:.3g} m\n",
               f.source, f.start_deg, f.end_deg, rows, f.rounding_m, f.rounding_stated ? "stated" : "from its decimals",
               f.dy_m, f.smoothing, sm_source, f.max_deviation_m, f.rms_deviation_m);
    const auto steps = [](const std::vector<TableStep>& v, bool with_origin) {
      std::string s;
      for (const TableStep& b : v) {
        s += fmt::format("{}{:.4f} deg ({:+.4g} m/rad^2{})", s.empty() ? "" : ", ", b.angle_deg, b.step_m_per_rad2,
                         with_origin ? (b.given ? ", given" : ", found") : "");
      }
      return s;
    };
    if (!f.breaks.empty()) {
      fmt::print("  acceleration steps kept (lift and slope continuous): {}\n", steps(f.breaks, true));
    }
    if (!f.smoothed_steps.empty()) {
      fmt::print("  acceleration steps the fit smooths away (program.table_breaks_deg keeps them): {}\n",
                 steps(f.smoothed_steps, false));
    }
  }
}

// One line of simulate's text output about r.flights[index], e.g. "flight 2:
// lift-off on the return at cam 242.04 deg (drive 242.11 deg), ...".
std::string flight_text(const SimulationResult& r, std::size_t index) {
  const Flight& f = r.flights[index];
  const auto& segments = r.program->segments();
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

// Theory's SVAJ per segment, one line per quantity: the signed largest and
// smallest value, each with its cam angle.
void print_segment_extrema(const nlohmann::json& segments) {
  fmt::print("segments: signed extrema (value at cam angle, deg)\n");
  for (const nlohmann::json& g : segments) {
    const std::string where = fmt::format("{:>2} {:<6} {:>7.2f} - {:>6.2f} deg", g["index"].get<std::size_t>(),
                                          g["kind"].get<std::string>(), g["start_deg"].get<double>(),
                                          g["end_deg"].get<double>());
    const char* quantities[][2] = {{"lift_m", "lift_cam_angle_deg"},
                                   {"velocity_m_per_s", "velocity_cam_angle_deg"},
                                   {"acceleration_m_per_s2", "acceleration_cam_angle_deg"},
                                   {"jerk_m_per_s3", "jerk_cam_angle_deg"}};
    for (std::size_t q = 0; q < 4; ++q) {
      const nlohmann::json& v = g[quantities[q][0]];
      const nlohmann::json& at = g[quantities[q][1]];
      fmt::print("{:<30} {:<22} max {:>12.6g} at {:>7.2f}   min {:>12.6g} at {:>7.2f}\n", q == 0 ? where : "",
                 quantities[q][0], v["max"].get<double>(), at["max"].get<double>(), v["min"].get<double>(),
                 at["min"].get<double>());
    }
  }
}

}  // namespace

int run_plot(const PlotCliOptions& o) {
  std::ifstream in(o.run_json);
  if (!in) throw_input_error(o.run_json, "a readable coscad simulate JSON file", "a file that cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json run = nlohmann::json::parse(text.str(), nullptr, false);
  if (run.is_discarded() || !run.is_object() || !run.contains("criteria") || !run.contains("case")) {
    throw_input_error(o.run_json, "the JSON of coscad simulate --json", "a file that is not one");
  }
  if (!run.contains("trace_csv") || !run["trace_csv"].is_string()) {
    throw_input_error(o.run_json, "a run written with --json FILE and --csv FILE (its trace_csv names the CSV)",
                      "no trace_csv");
  }
  const std::filesystem::path csv =
      std::filesystem::path(o.run_json).parent_path() / run["trace_csv"].get<std::string>();
  std::ifstream csv_in(csv);
  if (!csv_in) throw_input_error(o.run_json + ": trace_csv", "a readable CSV beside the JSON", "'" + csv.string() + "'");
  std::stringstream csv_text;
  csv_text << csv_in.rdbuf();
  write_run_plots(o.out_dir, csv_text.str(), run, o.run_json);
  return 0;
}


int run_theory(const CommonOptions& o) {
  const TheoryResult r = theory_case(load_case(o));
  for (const std::string& w : r.geometry.warnings) fmt::print(stderr, "coscad: warning: {}\n", w);
  const nlohmann::json j = theory_to_json(r);
  if (!o.json.empty()) write_output(o.json, j.dump(2) + "\n");
  print_program_reports(r.table_fits, r.program_warnings, o.json != "-");
  if (o.json != "-") {
    nlohmann::json summary = j;
    summary.erase("segments");
    print_summary(summary);
    print_segment_extrema(j["segments"]);
  }
  return 0;
}

int run_simulate(const CommonOptions& o) {
  const Case c = load_case(o);
  const Setup setup = resolve(c);
  const std::string warning = rk4_stability_warning(setup);
  if (!warning.empty()) fmt::print(stderr, "coscad: warning: {}\n", warning);
  const SimulationResult r = simulate(setup);
  for (const std::string& w : r.warnings) fmt::print(stderr, "coscad: warning: {}\n", w);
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
  if (!o.csv.empty() && !o.json.empty() && o.json != "-" && o.csv != "-") {
    // The trace the JSON belongs to, relative to the JSON's folder (coscad plot).
    const auto json_dir = std::filesystem::absolute(o.json).parent_path();
    j["trace_csv"] = std::filesystem::absolute(o.csv).lexically_relative(json_dir).generic_string();
  }
  const std::string json_text = j.dump(2) + "\n";
  const std::string csv_text = o.csv.empty() && o.plot_dir.empty() ? "" : trace_csv(r);
  if (!o.csv.empty()) write_output(o.csv, csv_text);
  if (!o.json.empty()) write_output(o.json, json_text);
  if (!o.plot_dir.empty()) write_run_plots(o.plot_dir, csv_text, j);
  print_program_reports(r.table_fits, r.program_warnings, o.json != "-");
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
  MonteCarloOptions mo{o.samples, o.seed, o.threads, {}, false};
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
  if (!is_random(base.lift_error.mode)) {
    throw_input_error("lift_error.mode", "simulated, inspection_sampled or inspection_like for lift-error",
                      "'" + to_string(base.lift_error.mode) + "'");
  }
  const Setup setup = resolve(base);
  const std::string out = lift_error_csv(base, lift_error_realisations(setup, o.realisations));
  write_output(o.common.csv, out);
  return 0;
}

int run_study_command(const StudyCliOptions& o) {
  const Case c = load_case(o.common);
  require_cuttable(resolve(c));  // the studies' own runs need a cam that can be cut
  const nlohmann::json j = run_study(o.name, c, o.samples, o.seed);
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
      if (p.contains("refused")) fmt::print("refused: {}\n", p["refused"].get<std::string>());
      else print_summary(p["criteria"]);
    }
  }
  return 0;
}

int run_profile(const ProfileCliOptions& o) {
  if (o.common.csv.empty() && o.svg.empty()) throw_input_error("profile", "--csv FILE and/or --svg FILE", "neither");
  const double per_turn = 360.0 / o.step_deg;
  if (!(o.step_deg > 0.0 && o.step_deg <= 1.0) || std::abs(per_turn - std::round(per_turn)) > 1e-9 * per_turn) {
    throw_input_error("--step", "a step in (0, 1] deg that divides 360 deg", format_number(o.step_deg));
  }
  if (!(o.roller_at_deg >= 0.0 && o.roller_at_deg < 360.0)) {
    throw_input_error("--roller-at", "a cam angle in [0, 360) deg", format_number(o.roller_at_deg));
  }
  const Case c = load_case(o.common);
  const Setup setup = resolve(c);
  const Excitation& excitation = setup.excitation;
  const CamProgram& program = *setup.program;
  const CamGeometry g = make_cam_geometry(c.model.cam);
  const LiftProfile& lift = setup.machined_lift();
  const std::vector<ProfileRow> rows = cam_profile(g, lift, program, o.step_deg);
  const std::string csv =
      profile_csv(rows, program, g, excitation.lift ? std::optional(c.lift_error.mode) : std::nullopt);
  const ProfileRow at = profile_row(g, lift, program, o.roller_at_deg);
  const std::string svg = o.svg.empty() ? "" : profile_svg(rows, g, at);
  if (!o.common.csv.empty()) write_output(o.common.csv, csv);
  if (!o.svg.empty()) write_output(o.svg, svg);
  return 0;
}

int run_keys() {
  fmt::print("| key | expected | default | thesis symbol |\n|---|---|---|---|\n");
  for (const std::vector<CaseKeyInfo>& keys : {case_key_info(), segment_key_info()}) {
    for (const CaseKeyInfo& k : keys) {
      fmt::print("| `{}` | {} | {} | {} |\n", k.key, k.description, k.default_value, k.symbol);
    }
  }
  return 0;
}

}  // namespace coscad::cli
