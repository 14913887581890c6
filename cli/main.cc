// coscad: the command-line program, a thin layer over engine/, validation/
// and reports/. Verbs: theory, simulate, validate (README).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/sensitivity_command.h"
#include "cli/commit.h"  // generated: COSCAD_COMMIT (cmake/commit_header.cmake)
#include "engine/distributed.h"
#include "engine/process_memory.h"
#include "engine/run.h"
#include "reference/input_error.h"

namespace {
// MPI (optional build) lives for the whole process; only rank 0 writes.
struct DistributedSession {
  DistributedSession(int* argc, char*** argv) { coscad::distributed_init(argc, argv); }
  ~DistributedSession() { coscad::distributed_finalize(); }
};
}  // namespace

int main(int argc, char** argv) {
  coscad::keep_freed_memory();  // many runs in one process: no page faults after the first
  DistributedSession session(&argc, &argv);
  CLI::App app{"coscad: cam-follower system dynamics (COSCAD reference implementation)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("coscad ") + COSCAD_VERSION + " (commit " + COSCAD_COMMIT + ")");
  coscad::cli::CommonOptions theory_opts, simulate_opts;
  coscad::cli::ValidateOptions validate_opts;

  auto add_case_options = [](CLI::App* sub, coscad::cli::CommonOptions& o) {
    sub->add_option("case", o.case_file, "case file (TOML); default: the thesis's basic data");
    sub->add_option("--set", o.assignments, "override a case key: key=value (repeatable)");
    sub->add_option("--json", o.json, "write JSON to FILE, or - for standard output");
  };
  CLI::App* theory = app.add_subcommand("theory", "theoretical maxima, cam properties and closed-form frequencies");
  add_case_options(theory, theory_opts);
  CLI::App* simulate = app.add_subcommand("simulate", "simulate the dynamics and report the criteria");
  add_case_options(simulate, simulate_opts);
  simulate->add_option("--csv", simulate_opts.csv, "write the reported cycle's trace as CSV");
  simulate->add_flag("--no-timing", simulate_opts.no_timing, "leave the wall time out of the JSON (byte-for-byte runs)");
  simulate->add_option("--repeat", simulate_opts.repeat,
                       "run the case N times in this process and record each run's wall time "
                       "(solver.wall_time_repeats_s); the runs must agree to the bit, the first is written")
      ->check(CLI::Range(1, 1000));
  simulate->add_option("--plot", simulate_opts.plot_dir,
                       "draw the run's figures (PNG and SVG) into DIR/figures, as coscad plot does");
  coscad::cli::PlotCliOptions plot_opts;
  CLI::App* plot = app.add_subcommand("plot", "figures of a simulate run from its JSON and CSV (PNG and SVG)");
  plot->add_option("run", plot_opts.run_json, "the run's JSON, written with --json FILE --csv FILE")->required();
  plot->add_option("--out", plot_opts.out_dir, "folder for traces/ and figures/")->required();
  coscad::cli::MonteCarloCliOptions mc_opts;
  CLI::App* montecarlo = app.add_subcommand("montecarlo", "criteria statistics over lift-error realisations");
  add_case_options(montecarlo, mc_opts.common);
  montecarlo->add_option("--samples", mc_opts.samples, "number of realisations")->required()->check(CLI::Range(1, 10000000));
  montecarlo->add_option("--seed", mc_opts.seed, "base seed; realisation i uses a seed derived from it")
      ->required()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9007199254740992}));  // as lift_error.seed
  montecarlo->add_option("--threads", mc_opts.threads, "worker threads (default: every core)")->check(CLI::Range(1, 1024));
  coscad::cli::LiftErrorCliOptions le_opts;
  CLI::App* lift_error = app.add_subcommand("lift-error", "write discrete lift-error realisations as an inspection CSV");
  lift_error->add_option("case", le_opts.common.case_file, "case file (TOML); default: the thesis's basic data");
  lift_error->add_option("--set", le_opts.common.assignments, "override a case key: key=value (repeatable)");
  lift_error->add_option("--csv", le_opts.common.csv, "write the CSV to FILE, or - for standard output")->required();
  lift_error->add_option("--realisations", le_opts.realisations, "number of realisations (columns)")->check(CLI::Range(1, 1000));
  coscad::cli::StudyCliOptions study_opts;
  CLI::App* study = app.add_subcommand("study", "numerical studies and the validation's own (see README)");
  study->add_option("name", study_opts.name,
                    "solvers | convergence | step_table | ringing | jump_speed | precision | ratings | liftoff | "
                    "surge_pairs | manufactured | rigid_jump | residual_vibration | spring_modes | table_rounding")
      ->required();
  study->add_option("--samples", study_opts.samples,
                    "realisations for ratings and surge_pairs, shifted tables per law for table_rounding (default 100)")
      ->check(CLI::Range(1, 10000000));
  study->add_option("--seed", study_opts.seed, "seed of table_rounding's shifted tables (default 1)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9007199254740992}));  // as lift_error.seed
  add_case_options(study, study_opts.common);
  coscad::cli::JumpSpeedCliOptions js_opts;
  CLI::App* jump_speed = app.add_subcommand("jump-speed", "lowest cam speed at which the follower loses contact");
  add_case_options(jump_speed, js_opts.common);
  jump_speed->add_option("--resolution", js_opts.resolution_rpm, "bisection resolution in rpm (default 1)");
  coscad::cli::CompareOptions cmp_opts;
  CLI::App* compare = app.add_subcommand("compare", "score another tool's results against the benchmark kit");
  compare->add_option("results", cmp_opts.results_dir, "folder with NAME.csv and NAME.json per benchmark case")->required();
  compare->add_option("--benchmark", cmp_opts.benchmark_dir, "benchmark kit folder (default: the source tree's data/benchmark)");
  compare->add_option("--report", cmp_opts.report_dir, "write the report (HTML and Markdown) to DIR");
  compare->add_option("--json", cmp_opts.json, "write the check results as JSON to FILE or -");
  compare->add_flag("--require-all", cmp_opts.require_all, "fail the cases that are not submitted");
  coscad::cli::SweepCliOptions sw_opts;
  CLI::App* sweep = app.add_subcommand("sweep", "criteria over the values of one case key (sensitivity studies)");
  sweep->add_option("values", sw_opts.assignment, "KEY=V1,V2,... (for example speed_rpm=1500,1700,1900)")->required();
  add_case_options(sweep, sw_opts.common);
  sweep->add_option("--samples", sw_opts.samples, "Monte Carlo realisations per point (random lift error)");
  sweep->add_option("--seed", sw_opts.seed, "base seed of the realisations")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9007199254740992}));  // as lift_error.seed
  sweep->add_option("--threads", sw_opts.threads, "worker threads (default: every core)")->check(CLI::Range(1, 1024));
  coscad::cli::ProfileCliOptions pr_opts;
  CLI::App* profile = app.add_subcommand("profile", "the cam's pitch curve and surface for manufacture (CSV, SVG)");
  profile->add_option("case", pr_opts.common.case_file, "case file (TOML); default: the thesis's basic data");
  profile->add_option("--set", pr_opts.common.assignments, "override a case key: key=value (repeatable)");
  profile->add_option("--csv", pr_opts.common.csv, "write the profile points to FILE, or - for standard output");
  profile->add_option("--svg", pr_opts.svg, "draw the cam, base circle, pitch curve and roller to FILE");
  profile->add_option("--step", pr_opts.step_deg, "cam angle step in degrees (default 0.1)");
  profile->add_option("--roller-at", pr_opts.roller_at_deg, "cam angle of the roller drawn in the SVG (default 0)");
  coscad::cli::SensitivityCliOptions sens_opts;
  CLI::App* sensitivity = app.add_subcommand("sensitivity", "derivatives and elasticities of every criterion to the keys "
                                                            "(tornado charts); with --ranges a Morris screening");
  add_case_options(sensitivity, sens_opts.common);
  sensitivity->add_option("--keys", sens_opts.keys, "K1,K2,... numeric case keys (default: every physical key)");
  sensitivity->add_option("--criteria", sens_opts.criteria, "C1,C2,... criteria by dotted name (default: all)");
  sensitivity->add_flag("--jump-speed", sens_opts.jump_speed, "include the jump onset (jump_onset_rpm)");
  sensitivity->add_option("--step", sens_opts.step, "relative step h/x of the larger step (default 1e-3)");
  sensitivity->add_option("--jump-step", sens_opts.jump_step, "relative step for the jump onset (default 1e-2)");
  sensitivity->add_flag("--keep-solver", sens_opts.keep_solver, "run on the case's solver (default: rk45 at rtol 1e-10)");
  sensitivity->add_option("--threads", sens_opts.threads, "worker threads (default: every core)")->check(CLI::Range(1, 1024));
  sensitivity->add_option("--plot", sens_opts.plot_dir, "draw a tornado chart per criterion (PNG and SVG) into DIR");
  sensitivity->add_option("--ranges", sens_opts.ranges, "CSV key,low,high per line: Morris screening over the ranges");
  sensitivity->add_option("--trajectories", sens_opts.trajectories, "Morris trajectories (default 10)");
  sensitivity->add_option("--levels", sens_opts.levels, "Morris grid levels, even (default 4)");
  sensitivity->add_option("--seed", sens_opts.seed, "seed of the Morris trajectories (default 1)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{9007199254740992}));
  coscad::cli::DesignSpringCliOptions spring_opts;
  coscad::cli::DesignFlywheelCliOptions flywheel_opts;
  CLI::App* design = app.add_subcommand("design", "size the return spring or the flywheel");
  design->require_subcommand(1);
  CLI::App* design_spring = design->add_subcommand("spring", "least preload (with --rate, also the rate) for a jump margin");
  add_case_options(design_spring, spring_opts.common);
  design_spring->add_option("--target-rpm", spring_opts.target_rpm, "the operating speed in rpm")->required();
  design_spring->add_option("--margin", spring_opts.margin, "jump onset / target speed (default 1.1)");
  design_spring->add_flag("--rate", spring_opts.rate, "also choose spring.stiffness_N_per_m (least peak contact force)");
  CLI::App* design_flywheel = design->add_subcommand("flywheel", "extra camshaft inertia for a coefficient of speed fluctuation");
  add_case_options(design_flywheel, flywheel_opts.common);
  design_flywheel->add_option("--fluctuation", flywheel_opts.fluctuation, "C = (w_max - w_min) / w, in (0, 1)")->required();
  CLI::App* keys = app.add_subcommand("keys", "list every case key with its range, unit and thesis symbol");
  CLI::App* validate = app.add_subcommand("validate", "reproduce the thesis's tables and closed forms");
  validate->add_option("--suite", validate_opts.suites, "run only this suite (repeatable)");
  validate->add_option("--report", validate_opts.report_dir, "write the report (HTML and Markdown) to DIR");
  validate->add_option("--json", validate_opts.json, "write the check results as JSON to FILE or -");
  validate->add_flag("--no-timing", validate_opts.no_timing, "leave wall times out of the JSON and the report");
  validate->add_option("--samples", validate_opts.samples,
                       "realisations per family of the joint suite (default: the family's, 200)")
      ->check(CLI::Range(2, 100000));
  validate->add_option("--data", validate_opts.data_dir, "validation data folder (default: the source tree's data/)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every misuse of the command line (an
    // unknown option, a missing or out-of-range argument) is bad input:
    // CLI11's message, exit 2 (README, "Exit status"), not CLI11's own codes.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*theory) return coscad::cli::run_theory(theory_opts);
    if (*simulate) return coscad::cli::run_simulate(simulate_opts);
    if (*validate) return coscad::cli::run_validate(validate_opts);
    if (*keys) return coscad::cli::run_keys();
    if (*montecarlo) return coscad::cli::run_montecarlo_command(mc_opts);
    if (*lift_error) return coscad::cli::run_lift_error(le_opts);
    if (*study) return coscad::cli::run_study_command(study_opts);
    if (*compare) return coscad::cli::run_compare(cmp_opts);
    if (*jump_speed) return coscad::cli::run_jump_speed(js_opts);
    if (*sweep) return coscad::cli::run_sweep_command(sw_opts);
    if (*profile) return coscad::cli::run_profile(pr_opts);
    if (*plot) return coscad::cli::run_plot(plot_opts);
    if (*sensitivity) return coscad::cli::run_sensitivity_command(sens_opts);
    if (*design_spring) return coscad::cli::run_design_spring(spring_opts);
    if (*design_flywheel) return coscad::cli::run_design_flywheel(flywheel_opts);
  } catch (const coscad::InputError& e) {
    std::cerr << "coscad: error: " << e.what() << '\n';
    return 2;
  } catch (const coscad::SolverFailure& e) {
    std::cerr << "coscad: error: " << e.what() << '\n';
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "coscad: internal error: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
