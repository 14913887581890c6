// The thesis's basic data (section 5.4) through the library, without the
// engine: build the 7-DOF CamFollowerSystem, integrate one cam cycle with
// the RK45 integrator on the 0.1 degree output grid, and compute the
// criteria. Prints the spring preload and the rise maximum contact force,
// as `coscad simulate --set solver.method=rk45 --set cycles=1` reports them
// (derived.preload_N, criteria.contact_force_N.rise_max).
#include <cstdio>
#include <numbers>
#include <span>
#include <vector>

#include "reference/cam_follower_system.h"
#include "reference/criteria.h"
#include "reference/input_error.h"
#include "reference/parameters.h"
#include "solvers/rk45_integrator.h"

int main() {
  const coscad::CamFollowerSystem system(coscad::thesis_basic_parameters());
  const double omega = system.derived().omega_rad_per_s;
  constexpr std::size_t kPoints = 3600;  // 360 degrees at 0.1 degree
  const double dt = 0.1 * std::numbers::pi / 180.0 / omega;
  std::vector<double> grid(kPoints);
  for (std::size_t k = 0; k < kPoints; ++k) grid[k] = static_cast<double>(k) * dt;

  coscad::Rk45Options options;  // the CLI's rk45 settings
  options.rtol = 1e-8;
  options.atol = 1e-12;
  options.beta = 0.04;
  options.max_steps = 100'000'000;
  std::vector<coscad::SystemSample> cycle;
  std::vector<double> x = system.initial_state();
  coscad::Rk45Integrator(options).integrate(
      system, x, 0.0, static_cast<double>(kPoints) * dt, grid,
      [&](double t, std::span<const double> state) { cycle.push_back(system.sample(t, state)); }, system,
      [](double, std::span<double>, std::size_t, int) {});
  const coscad::Criteria criteria = coscad::compute_criteria(cycle, system.program(), omega);

  std::printf("preload_N %s\n", coscad::format_number(system.derived().preload_N).c_str());
  std::printf("contact_force_N.rise_max %s\n", coscad::format_number(*criteria.contact_force_rise_max_N).c_str());
  return 0;
}
