// The verbs `coscad sensitivity` (local derivatives and elasticities, or
// with --ranges a Morris screening over tolerance ranges) and `coscad design
// spring|flywheel` (engine/sensitivity.h, engine/morris.h, engine/design.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace coscad::cli {

struct SensitivityCliOptions {
  CommonOptions common;
  std::string keys;      // K1,K2,...
  std::string criteria;  // C1,C2,...
  bool jump_speed = false;
  double step = 1e-3;
  double jump_step = 1e-2;
  bool keep_solver = false;
  unsigned threads = 0;
  std::string plot_dir;
  // Morris screening (--ranges FILE)
  std::string ranges;
  std::size_t trajectories = 10;
  std::size_t levels = 4;
  std::uint64_t seed = 1;
};
int run_sensitivity_command(const SensitivityCliOptions& o);

struct DesignSpringCliOptions {
  CommonOptions common;
  double target_rpm = 0.0;
  double margin = 1.1;
  bool rate = false;
};
int run_design_spring(const DesignSpringCliOptions& o);

struct DesignFlywheelCliOptions {
  CommonOptions common;
  double fluctuation = 0.0;
};
int run_design_flywheel(const DesignFlywheelCliOptions& o);

}  // namespace coscad::cli
