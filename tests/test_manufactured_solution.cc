// The manufactured solution of the whole model (validation/
// manufactured_solution.h): the source makes the chosen trajectory exact, and
// the check is sensitive, so a model that differs from the documented
// equations (here by one parameter) is caught.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "engine/case_keys.h"
#include "solvers/rk4_integrator.h"
#include "validation/manufactured_solution.h"

using namespace coscad;

namespace {

// Largest contact-force error [N] of RK4 at `steps` steps over the interval,
// integrating `model` with the source manufactured for `documented`.
double rk4_error(const CamFollowerSystem& model, const CamFollowerSystem& documented, std::size_t steps) {
  const ManufacturedSolution ms(documented);
  const ManufacturedSystem sys{&model, &ms};
  const std::array<double, 14> x0 = ms.state(ms.t_begin());
  std::vector<double> x(x0.begin(), x0.end());
  double worst = 0.0;
  Rk4Integrator().integrate(sys, x, ms.t_begin(), (ms.t_end() - ms.t_begin()) / static_cast<double>(steps), steps,
                            [&](double t, std::span<const double> y) {
                              worst = std::max(worst, std::abs(ms.contact_force_N(y) -
                                                               ms.contact_force_N(ms.state(t))));
                            });
  return worst;
}

CamFollowerParameters with(std::initializer_list<std::string> settings) {
  Case c;
  apply_assignment(c, "spring.surge=true");
  for (const std::string& s : settings) apply_assignment(c, s);
  return c.model;
}

}  // namespace

TEST_CASE("the manufactured trajectory is the exact solution with its source", "[manufactured]") {
  const CamFollowerSystem model(with({}));
  // 3200 steps of 0.025 deg: RK4's error is ~4e-4 N of a ~260 N force.
  constexpr double kExactWithinN = 1e-3;  // RK4's own error at this step, with a margin of 2.5
  CHECK(rk4_error(model, model, 3200) < kExactWithinN);
}

TEST_CASE("a model that differs from the documented equations is caught", "[manufactured]") {
  // 1 % more guide friction in the model than in the equations the source
  // was built from: the force error is then set by the model, not by RK4.
  const CamFollowerSystem documented(with({}));
  const CamFollowerSystem model(with({"follower.friction_coefficient=0.0808"}));
  constexpr double kDetectedAboveN = 1e-2;  // ten times the exact run's bound
  CHECK(rk4_error(model, documented, 3200) > kDetectedAboveN);
}

TEST_CASE("the manufactured solution needs the seven-degree-of-freedom model", "[manufactured]") {
  const CamFollowerSystem model(with({"spring.surge=false"}));
  CHECK_THROWS(ManufacturedSolution(model));
}
