#include "validation/liftoff_study.h"

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "solvers/cvode_integrator.h"
#include "solvers/rk45_integrator.h"
#include "validation/liftoff_platform.h"

namespace coscad {
namespace {

using liftoff::Platform;

template <class Run>
double located(Run run) {
  bool contact = true;
  double t_event = std::nan("");
  const auto force = make_event_functions(1, [&](double, std::span<const double> x, std::span<double> g) {
    g[0] = liftoff::contact_force_per_mass(contact, x);
  });
  std::vector<double> x = liftoff::initial_state();
  const std::vector<double> grid{0.0};
  run(Platform{&contact}, x, grid, force, [&](double t, std::span<double>, std::size_t, int) {
    t_event = t;
    contact = false;
  });
  return t_event;
}

}  // namespace

nlohmann::json liftoff_study() {
  const double t_star = liftoff::separation_time_s();
  const double t_end = 0.02;
  auto nothing = [](double, std::span<const double>) {};
  const double rk45 = located([&](const Platform& p, std::vector<double>& x, const std::vector<double>& grid,
                                  const auto& events, auto on_event) {
    Rk45Options o;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    Rk45Integrator(o).integrate(p, x, 0.0, t_end, grid, nothing, events, on_event);
  });
  const double cvode = located([&](const Platform& p, std::vector<double>& x, const std::vector<double>& grid,
                                   const auto& events, auto on_event) {
    CvodeOptions o;
    o.rtol = 1e-11;
    o.atol = 1e-14;
    CvodeIntegrator(o).integrate(p, x, 0.0, t_end, grid, nothing, events, on_event);
  });
  return {{"analytic_s", t_star},
          {"rk45", {{"located_s", rk45}, {"error_s", std::abs(rk45 - t_star)}}},
          {"cvode", {{"located_s", cvode}, {"error_s", std::abs(cvode - t_star)}}}};
}

}  // namespace coscad
