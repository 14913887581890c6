// The verbs of the command line; each returns the process exit code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace coscad::cli {

struct CommonOptions {
  std::string case_file;
  std::vector<std::string> assignments;
  std::string json;
  std::string csv;
  bool no_timing = false;
  // simulate: runs of the case in this process (timing: the first pays for
  // first-touch memory, the later ones show the steady state).
  std::size_t repeat = 1;
  std::string plot_dir;  // simulate --plot DIR
};

struct ValidateOptions {
  bool no_timing = false;
  std::vector<std::string> suites;
  std::string report_dir;
  std::string json;
  std::string data_dir;
  std::size_t samples = 0;  // joint suite: realisations per family (0: the family's)
};

int run_theory(const CommonOptions& o);
int run_simulate(const CommonOptions& o);
int run_validate(const ValidateOptions& o);

struct CompareOptions {
  std::string results_dir;
  std::string benchmark_dir;
  std::string report_dir;
  std::string json;
  bool require_all = false;
};
int run_compare(const CompareOptions& o);
int run_keys();

struct MonteCarloCliOptions {
  CommonOptions common;
  std::size_t samples = 200;
  std::uint64_t seed = 1;
  unsigned threads = 0;
};
int run_montecarlo_command(const MonteCarloCliOptions& o);

struct LiftErrorCliOptions {
  CommonOptions common;
  std::size_t realisations = 1;
};
int run_lift_error(const LiftErrorCliOptions& o);

struct StudyCliOptions {
  CommonOptions common;
  std::string name;
  std::size_t samples = 100;  // realisations, for ratings and surge_pairs with lift error; tables, table_rounding
  std::uint64_t seed = 1;     // table_rounding's shifted tables
};
int run_study_command(const StudyCliOptions& o);

struct SweepCliOptions {
  CommonOptions common;
  std::string assignment;  // KEY=V1,V2,...
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  unsigned threads = 0;
};
int run_sweep_command(const SweepCliOptions& o);

struct JumpSpeedCliOptions {
  CommonOptions common;
  double resolution_rpm = 1.0;
};
int run_jump_speed(const JumpSpeedCliOptions& o);

struct ProfileCliOptions {
  CommonOptions common;
  std::string svg;
  double step_deg = 0.1;
  double roller_at_deg = 0.0;
};
int run_profile(const ProfileCliOptions& o);

struct PlotCliOptions {
  std::string run_json;
  std::string out_dir;
};
int run_plot(const PlotCliOptions& o);

}  // namespace coscad::cli
