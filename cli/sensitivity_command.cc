#include "cli/sensitivity_command.h"

#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/design.h"
#include "engine/distributed.h"
#include "engine/morris.h"
#include "engine/output_file.h"
#include "engine/sensitivity.h"
#include "reference/input_error.h"
#include "reports/tornado_chart.h"

namespace coscad::cli {
namespace {

Case load(const CommonOptions& o) {
  Case c;
  if (!o.case_file.empty()) load_case_file(c, o.case_file);
  for (const std::string& a : o.assignments) apply_assignment(c, a);
  return c;
}

std::vector<std::string> split_list(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::stringstream ss(text);
  for (std::string v; std::getline(ss, v, ',');) {
    if (v.empty()) throw_input_error(option, "a comma-separated list of names", "'" + text + "'");
    out.push_back(v);
  }
  return out;
}

void write_json(const CommonOptions& o, const nlohmann::json& j) {
  if (!o.json.empty() && distribution().rank == 0) write_output(o.json, j.dump(2) + "\n");
}

bool print_text(const CommonOptions& o) { return o.json != "-" && distribution().rank == 0; }

}  // namespace

int run_sensitivity_command(const SensitivityCliOptions& o) {
  const Case c = load(o.common);
  if (!o.ranges.empty()) {
    MorrisOptions mo;
    mo.ranges = read_ranges_file(o.ranges);
    mo.criteria = split_list(o.criteria, "--criteria");
    mo.trajectories = o.trajectories;
    mo.levels = o.levels;
    mo.seed = o.seed;
    mo.threads = o.threads;
    if (!o.keys.empty()) throw_input_error("--keys", "no --keys with --ranges (the ranges file names the keys)", o.keys);
    if (o.jump_speed) throw_input_error("--jump-speed", "no --jump-speed with --ranges (local sensitivity only)", "both");
    const MorrisResult r = morris_screening(c, mo);
    const nlohmann::json j = morris_to_json(r);
    write_json(o.common, j);
    if (print_text(o.common)) fmt::print("{}", morris_table(r));
    if (!o.plot_dir.empty() && distribution().rank == 0) write_morris_charts(o.plot_dir, j);
    return 0;
  }
  SensitivityOptions so;
  so.keys = split_list(o.keys, "--keys");
  so.criteria = split_list(o.criteria, "--criteria");
  so.jump_speed = o.jump_speed;
  so.relative_step = o.step;
  so.jump_relative_step = o.jump_step;
  so.keep_solver = o.keep_solver;
  so.threads = o.threads;
  const SensitivityResult r = local_sensitivity(c, so);
  const nlohmann::json j = sensitivity_to_json(r);
  write_json(o.common, j);
  if (print_text(o.common)) fmt::print("{}", sensitivity_table(r));
  if (!o.plot_dir.empty()) {
    write_tornado_charts(o.plot_dir, j);
    if (print_text(o.common)) fmt::print("\ntornado charts: {}/report.html\n", o.plot_dir);
  }
  return 0;
}

int run_design_spring(const DesignSpringCliOptions& o) {
  SpringDesignOptions so;
  so.target_rpm = o.target_rpm;
  so.margin = o.margin;
  so.rate = o.rate;
  const SpringDesign d = design_spring(load(o.common), so);
  const nlohmann::json j = spring_design_to_json(d);
  write_json(o.common, j);
  if (print_text(o.common)) {
    fmt::print("spring.initial_compression_m                     {:.6g}  (preload {:.6g} N; {:.6g} m jumps)\n",
               d.initial_compression_m, d.preload_N, d.jumping_compression_m);
    fmt::print("spring.stiffness_N_per_m                         {:.6g}\n", d.stiffness_N_per_m);
    fmt::print("design speed (margin x target)                   {:.6g} rpm\n", d.design_rpm);
    if (d.onset.found) fmt::print("jump onset                                       {:.6g} rpm\n", d.onset.onset_rpm);
    else fmt::print("jump onset                                       none below 100000 rpm\n");
    fmt::print("at the target speed: contact force max           {:.6g} N\n", d.contact_force_max_N);
    fmt::print("at the target speed: contact stress max          {:.6g} Pa\n", d.contact_stress_max_Pa);
    if (d.spring_margin_min) fmt::print("at the target speed: spring margin min           {:.6g}\n", *d.spring_margin_min);
    fmt::print("simulations                                      {}\n", d.simulations);
  }
  return 0;
}

int run_design_flywheel(const DesignFlywheelCliOptions& o) {
  const FlywheelDesign d = design_flywheel(load(o.common), o.fluctuation);
  const nlohmann::json j = flywheel_design_to_json(d);
  write_json(o.common, j);
  if (print_text(o.common)) {
    fmt::print("energy excursion of the cam torque dE            {:.6g} J (mean torque {:.6g} N m)\n", d.energy_J,
               d.mean_torque_N_m);
    fmt::print("camshaft inertia for C = {:<10.4g}              {:.6g} kg m^2 (dE / (C w^2))\n", d.fluctuation,
               d.required_inertia_kg_m2);
    fmt::print("extra inertia (over camshaft.inertia_kg_m2 {:.4g}) {:.6g} kg m^2\n", d.camshaft_inertia_kg_m2,
               d.extra_inertia_kg_m2);
    fmt::print("torsional model: speed_variation_pct             {:.6g} -> {:.6g}\n", d.speed_variation_pct_before,
               d.speed_variation_pct_after);
    fmt::print("torsional model: (w_max - w_min) / w             {:.6g} -> {:.6g} ({} C)\n", d.fluctuation_before,
               d.fluctuation_after, d.fluctuation_after <= d.fluctuation ? "within" : "NOT within");
  }
  return 0;
}

}  // namespace coscad::cli
