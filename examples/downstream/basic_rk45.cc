// The thesis's basic data (section 5.4) through the public C++ API
// (<coscad/coscad.h>, docs/api.md): the case built in code, with no case
// file, run with RK45 for one cam cycle, and its criteria printed by name.
// Prints one "name value" line per number: derived.preload_N as preload_N,
// then every criterion under its dotted name (contact_force_N.rise_max,
// ...), the same numbers to the bit as
//   coscad simulate --set solver.method=rk45 --set cycles=1 --json -
// writes under "derived" and "criteria" (shortest round-trip text).
// Exit status as the CLI's: 2 for bad input, 4 for a solver failure.
#include <cstdio>
#include <exception>

#include <coscad/coscad.h>

int main() {
  try {
    coscad::Case c;  // the basic data: cycloidal D-R-D-R-D at 1500 rpm
    c.solver.method = coscad::SolverMethod::rk45;  // rtol 1e-8, atol 1e-12 by default, as the CLI's
    c.cycles = 1;
    const coscad::SimulationResult r = coscad::simulate_case(c);  // checks the case, then runs it

    std::printf("preload_N %s\n", coscad::format_number(r.derived.preload_N).c_str());
    for (const auto& [name, value] : coscad::criteria_by_name(r.criteria)) {
      std::printf("%s %s\n", name.c_str(), coscad::format_number(value).c_str());
    }
    return 0;
  } catch (const coscad::InputError& e) {  // a bad key, range or file (and an undercut cam)
    std::fprintf(stderr, "basic_rk45: %s\n", e.what());
    return 2;
  } catch (const coscad::SolverFailure& e) {  // time, cam angle, state and the solver's words
    std::fprintf(stderr, "basic_rk45: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "basic_rk45: internal error: %s\n", e.what());
    return 3;
  }
}
