// coscad's integrators against compiled peers on the same right-hand side,
// in one process, at matched achieved error. Speed is measured here, never
// asserted in a test (the ctest smoke run only checks that it runs).
//
// Problem: the basic case (the built-in thesis data: cycloidal rise and
// return, 1500 rpm, surge on, 14 states, no lift error), 3 cycles from the
// static-equilibrium initial state, reported on the 0.1-degree output grid
// of all 3 cycles (10,801 times, t = 0 and t_end included): coscad's
// CamFollowerSystem as `coscad simulate --set solver.method=rk45` builds
// it. Every method integrates that one object's rhs(t, x, dxdt); coscad's
// own methods also use its split form (solvers/ode_system.h) and its event
// functions, as engine/run.cc does.
//
// Methods:
//   coscad RK45, events     solvers/rk45_integrator.h with the system as its
//                           event functions (contact, friction reversal) and
//                           a callback, as engine/run.cc calls it
//   coscad RK45, no events  the same integrator without event functions
//   coscad DOP853, events / no events
//                           solvers/dop853_integrator.h (order 8, its 7th-order
//                           dense output, DOP853's controller), the same way
//   odeint dopri5, vector   Boost.Odeint runge_kutta_dopri5, controlled with
//                           dense output (make_dense_output), integrate_times
//                           over the grid, state std::vector<double>
//   odeint dopri5, array    the same on std::array<double, 14> (no heap,
//                           loops of fixed length: the peer's fastest form)
//   odeint fehlberg78       runge_kutta_fehlberg78, controlled (odeint has no
//                           dense output for it): integrate_times steps to
//                           each output time, odeint's way for a grid
//   ARKODE DP5, Verner 8, Fehlberg 8
//                           SUNDIALS ARKODE ERKStep with the tables
//                           ARKODE_DORMAND_PRINCE_7_4_5, ARKODE_VERNER_8_5_6,
//                           ARKODE_FEHLBERG_13_7_8; its default controller
//                           and (Hermite) dense output, ERKStepEvolve
//                           (ARK_NORMAL) to each output time; one setting
//                           changed: up to kArkodeMaxErrTestFails error-test
//                           failures in a step (default 7), without which
//                           the 8th-order tables stop at some friction
//                           reversals at tight tolerances
// The peers have no event location: they integrate straight through the
// friction reversals (a jump of the Coulomb term), their standard usage.
//
// Tolerance: one number tau per run, rtol = tau and atol = tau x 1e-4 (the
// case's atol / rtol, 1e-12 / 1e-8, on every state), so tau = 1e-8 is the
// case default. Only rtol varied, atol fixed at 1e-12 would leave the error
// at a floor set by atol on the small states (camshaft and spring
// displacements of a few micrometres) from about rtol 1e-10 on.
//
// Error norm: E = RMS over the output grid of F_c - F_c,ref [N], the contact
// force (CamFollowerSystem::sample) of the method against the reference's
// at the same time. F_c is what the thesis tables report and the most
// sensitive output: K_h (about 1e9 N/m) times the contact deflection, so it
// amplifies the position error of the stiff contact. RMS, not the maximum:
// the maximum over the grid jumps by tens of percent with the step
// sequence (a change of rtol by one ulp moves it from 1.0e-6 to 1.5e-6 N),
// too noisy to match to 10 %; the maximum is printed too.
// Reference: coscad RK45 with events at tau = 1e-13. Not RK4 at a tiny step:
// RK4 crosses each friction reversal inside a step, where its local error
// drops to first order, so it would need a step far below what double
// rounding allows; RK45 with events restarts at each reversal and keeps its
// order. Printed checks: the reference against RK45 at tau = 1e-12 (its own
// convergence), odeint dopri5 at 1e-12 and ARKODE Verner 8 at 1e-12 (other
// code, other order, no events): 0.10, 0.25 and 0.34 of the target on the
// 3-cycle run. That is the floor of E (about 3e-8 N, every converging method
// levels off there, whatever its tau below 1e-10), presumably the rounding
// of the positions (ulp of 1e-2 m) times K_h, accumulated over 1e5-1e6
// steps. A matched E near the target thus carries about 10 % of floor.
// Target: E of coscad RK45 with events at tau = 1e-8.
//
// Matching: for every other method, tau is found by bisection in log tau on
// [1e-13, 1e-4] until E is within a factor kMatchFactor (10 %) of the
// target, or the closest of kMaxBisections runs is kept and marked.
//
// Timing: thread CPU time of the integration alone (the system is built
// once; the observer copies the state into a preallocated buffer; forces
// are computed afterwards, off the clock). For each method, --repeats pairs
// of alternating runs (coscad RK45 with events, the method, coscad RK45,
// ...); the time relative to coscad RK45 is the median of the per-pair
// ratios, the time the method's median. The last line,
// speedup_vs_best_peer: X, X = (fastest peer's time) / (coscad's fastest
// method's time), is the median of per-pair ratios of a final alternating
// series between those two; coscad's methods for X are those the engine
// runs, with events. rhs evaluations: coscad's own count (ExplicitRkStats); the
// peers', every call of the right-hand side through the adapter (initial
// step probes and dense-output extras included).
//
// Usage: peer_compiled [--quick] [--repeats N] [--sweep]
//   --quick    smoke run: 1 cycle, match within a factor 2, 1 pair
//   --repeats  timed pairs per method (default 21)
//   --sweep    also print E and rhs evaluations of every method at tau =
//              1e-6 .. 1e-12 (half decades): how each one's error falls
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "engine/case.h"
#include "engine/case_keys.h"
#include "engine/setup.h"
#include "engine/process_memory.h"
#include "reference/cam_follower_system.h"
#include "solvers/dop853_integrator.h"
#include "solvers/rk45_integrator.h"

namespace {

using coscad::CamFollowerSystem;

constexpr double kReferenceTau = 1e-13;  // RK45's rtol floor is 100 eps = 2.2e-14
constexpr double kCheckTau = 1e-12;      // the reference's checks
constexpr double kTargetTau = 1e-8;      // the case default (engine/case.h)
constexpr double kBisectLow = 1e-13;
constexpr double kBisectHigh = 1e-4;
constexpr int kMaxBisections = 30;
constexpr double kMatchFactor = 1.1;       // E within 10 % of the target
constexpr double kQuickMatchFactor = 2.0;  // --quick: a smoke run, not a measurement
constexpr double kInitialStepPeers = 1e-6;  // s; odeint needs a first step (0.009 deg at 1500 rpm)
constexpr long kArkodeMaxErrTestFails = 100;

[[noreturn]] void bad_input(const std::string& what, const std::string& expected, const std::string& got) {
  std::fprintf(stderr, "peer_compiled: %s must be %s, got '%s'\n", what.c_str(), expected.c_str(), got.c_str());
  std::exit(2);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The problem every method solves; states are written to a buffer of
// grid.size() x n values.
struct Problem {
  const CamFollowerSystem& system;
  std::vector<double> grid;
  double t_end;
  double atol_per_rtol;  // atol = this x rtol
  double rk45_beta;      // the case's controller setting
  std::size_t n;
};

struct Tolerance {
  double rtol, atol;
};
Tolerance tolerance(const Problem& p, double tau) { return {tau, tau * p.atol_per_rtol}; }

struct Run {
  std::size_t rhs_evaluations = 0;
  std::size_t events = 0;  // events located (coscad with events)
  double cpu_s = 0.0;
};

// rhs(t, x, dxdt) counting its calls: the peers' adapter.
struct CountedSystem {
  const CamFollowerSystem* system;
  std::size_t* calls;
  void operator()(std::span<const double> x, std::span<double> dxdt, double t) const {
    ++*calls;
    system->rhs(t, x, dxdt);
  }
};

using Integrate = std::function<Run(const Problem&, Tolerance, std::vector<double>& states)>;

struct Method {
  std::string name;
  bool coscad;  // one of coscad's integrators
  bool events;  // locates events
  Integrate run;
};

// One of coscad's explicit Runge-Kutta integrators (Rk45Integrator,
// Dop853Integrator), set up as engine/run.cc sets it up.
template <class Integrator, class Options>
Run coscad_explicit_rk(const Problem& p, Options o, bool events, std::vector<double>& states) {
  o.max_steps = 100'000'000;  // as engine/run.cc
  std::vector<double> x = p.system.initial_state();
  std::size_t k = 0;
  auto observer = [&](double, std::span<const double> s) {
    std::memcpy(states.data() + p.n * k++, s.data(), p.n * sizeof(double));
  };
  Run r;
  const double start = thread_cpu_seconds();
  coscad::ExplicitRkStats stats;
  if (events) {
    auto on_event = [&](double, std::span<double>, std::size_t, int) { ++r.events; };
    stats = Integrator(o).integrate(p.system, x, 0.0, p.t_end, p.grid, observer, p.system, on_event);
  } else {
    stats = Integrator(o).integrate(p.system, x, 0.0, p.t_end, p.grid, observer);
  }
  r.cpu_s = thread_cpu_seconds() - start;
  r.rhs_evaluations = stats.rhs_evaluations;
  return r;
}

Run coscad_rk45(const Problem& p, Tolerance tol, bool events, std::vector<double>& states) {
  coscad::Rk45Options o;
  o.rtol = tol.rtol;
  o.atol = tol.atol;
  o.beta = p.rk45_beta;
  return coscad_explicit_rk<coscad::Rk45Integrator>(p, o, events, states);
}

Run coscad_dop853(const Problem& p, Tolerance tol, bool events, std::vector<double>& states) {
  coscad::Dop853Options o;  // DOP853's own controller defaults, as engine/run.cc
  o.rtol = tol.rtol;
  o.atol = tol.atol;
  return coscad_explicit_rk<coscad::Dop853Integrator>(p, o, events, states);
}

// Boost.Odeint on State (std::vector<double> or std::array<double, N>).
enum class OdeintStepper { kDopri5Dense, kFehlberg78Controlled };

template <class State>
Run odeint_run(const Problem& p, Tolerance tol, OdeintStepper which, std::vector<double>& states) {
  namespace odeint = boost::numeric::odeint;
  Run r;
  const CountedSystem counted{&p.system, &r.rhs_evaluations};
  auto sys = [&](const State& x, State& dxdt, double t) {
    counted(std::span<const double>(x.data(), p.n), std::span<double>(dxdt.data(), p.n), t);
  };
  const std::vector<double> x0 = p.system.initial_state();
  State x{};
  if constexpr (std::is_same_v<State, std::vector<double>>) x.resize(p.n);
  std::copy(x0.begin(), x0.end(), x.begin());
  std::size_t k = 0;
  auto observer = [&](const State& s, double) {
    std::memcpy(states.data() + p.n * k++, s.data(), p.n * sizeof(double));
  };
  const double start = thread_cpu_seconds();
  if (which == OdeintStepper::kDopri5Dense) {
    auto stepper = odeint::make_dense_output(tol.atol, tol.rtol, odeint::runge_kutta_dopri5<State>());
    odeint::integrate_times(stepper, sys, x, p.grid.begin(), p.grid.end(), kInitialStepPeers, observer);
  } else {
    auto stepper = odeint::make_controlled(tol.atol, tol.rtol, odeint::runge_kutta_fehlberg78<State>());
    odeint::integrate_times(stepper, sys, x, p.grid.begin(), p.grid.end(), kInitialStepPeers, observer);
  }
  r.cpu_s = thread_cpu_seconds() - start;
  if (k != p.grid.size()) throw std::runtime_error("odeint reported " + std::to_string(k) + " output times");
  return r;
}

// SUNDIALS ARKODE ERKStep, every return code checked.
void check_sundials(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag));
}

int arkode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const auto* counted = static_cast<const CountedSystem*>(user);
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  (*counted)(std::span<const double>(N_VGetArrayPointer(y), n), std::span<double>(N_VGetArrayPointer(ydot), n), t);
  return 0;
}

struct SundialsContext {
  SUNContext ctx = nullptr;
  SundialsContext() { check_sundials(SUNContext_Create(nullptr, &ctx), "SUNContext_Create"); }
  ~SundialsContext() { SUNContext_Free(&ctx); }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
};

// ERKStep writes its failures to stderr as well; they are reported here.
Run arkode_run(const Problem& p, Tolerance tol, ARKODE_ERKTableID table, SUNContext ctx,
               std::vector<double>& states) {
  Run r;
  CountedSystem counted{&p.system, &r.rhs_evaluations};
  const std::vector<double> x0 = p.system.initial_state();
  N_Vector y = N_VNew_Serial(static_cast<sunindextype>(p.n), ctx);
  if (!y) throw std::runtime_error("N_VNew_Serial failed");
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(y));
  const double start = thread_cpu_seconds();
  void* mem = ERKStepCreate(arkode_rhs, 0.0, y, ctx);
  try {
    if (!mem) throw std::runtime_error("ERKStepCreate failed");
    check_sundials(ERKStepSetUserData(mem, &counted), "ERKStepSetUserData");
    check_sundials(ERKStepSStolerances(mem, tol.rtol, tol.atol), "ERKStepSStolerances");
    check_sundials(ERKStepSetTableNum(mem, table), "ERKStepSetTableNum");
    check_sundials(ERKStepSetMaxNumSteps(mem, 1'000'000), "ERKStepSetMaxNumSteps");
    check_sundials(ERKStepSetMaxErrTestFails(mem, kArkodeMaxErrTestFails), "ERKStepSetMaxErrTestFails");
    std::memcpy(states.data(), N_VGetArrayPointer(y), p.n * sizeof(double));  // grid[0] = t0
    for (std::size_t k = 1; k < p.grid.size(); ++k) {
      sunrealtype t_reached = 0.0;
      check_sundials(ERKStepEvolve(mem, p.grid[k], y, &t_reached, ARK_NORMAL), "ERKStepEvolve");
      std::memcpy(states.data() + p.n * k, N_VGetArrayPointer(y), p.n * sizeof(double));
    }
  } catch (...) {
    ERKStepFree(&mem);
    N_VDestroy(y);
    throw;
  }
  ERKStepFree(&mem);
  r.cpu_s = thread_cpu_seconds() - start;
  N_VDestroy(y);
  return r;
}

// The contact force at each grid time of a run's states.
std::vector<double> contact_forces(const Problem& p, const std::vector<double>& states) {
  std::vector<double> f(p.grid.size());
  for (std::size_t k = 0; k < p.grid.size(); ++k) {
    f[k] = p.system.sample(p.grid[k], std::span<const double>(states.data() + p.n * k, p.n)).contact_force_N;
  }
  return f;
}

struct ForceError {
  double rms_N = std::numeric_limits<double>::infinity();  // E
  double max_N = std::numeric_limits<double>::infinity();
};

ForceError force_error(const std::vector<double>& f, const std::vector<double>& ref) {
  double sum = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double d = f[k] - ref[k];
    sum += d * d;
    peak = std::max(peak, std::abs(d));
  }
  ForceError e{std::sqrt(sum / static_cast<double>(f.size())), peak};
  if (!std::isfinite(e.rms_N)) return {};  // a NaN anywhere: no error to match
  return e;
}

struct Trial {
  double tau = 0.0;
  ForceError error;
  Run run;
  std::string failure;  // a run that stopped (the solver's message)
};

Trial trial(const Method& m, const Problem& p, double tau, const std::vector<double>& ref_force,
            std::vector<double>& states) {
  Trial t;
  t.tau = tau;
  try {
    t.run = m.run(p, tolerance(p, tau), states);
    t.error = force_error(contact_forces(p, states), ref_force);
  } catch (const std::exception& e) {
    t.failure = e.what();
  }
  return t;
}

struct Matched {
  Trial trial;
  bool within = false;
};

// Bisection in log tau; a failed run counts as too large an error.
Matched match_error(const Method& m, const Problem& p, double target, double factor,
                    const std::vector<double>& ref_force, std::vector<double>& states) {
  double lo = std::log(kBisectLow), hi = std::log(kBisectHigh);
  Matched best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kMaxBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Trial t = trial(m, p, std::exp(mid), ref_force, states);
    const double distance = std::abs(std::log(t.error.rms_N / target));
    if (distance < best_distance) {
      best_distance = distance;
      best = {t, distance <= std::log(factor)};
    }
    if (best.within) break;
    if (t.error.rms_N > target) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return best;
}

struct Timed {
  double time_s = 0.0;  // median of the method's runs
  double ratio = 1.0;   // median of per-pair ratios to the base method
};

Timed time_pairs(const Problem& p, const Method& base, double base_tau, const Method& m, double tau, int repeats,
                 std::vector<double>& states) {
  std::vector<double> ratios, times;
  for (int i = 0; i < repeats; ++i) {
    const double tb = base.run(p, tolerance(p, base_tau), states).cpu_s;
    const double tm = m.run(p, tolerance(p, tau), states).cpu_s;
    ratios.push_back(tm / tb);
    times.push_back(tm);
  }
  return {median(times), median(ratios)};
}

std::string format_count(std::size_t v) {
  std::string s = std::to_string(v);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

std::vector<Method> all_methods(const Problem& p, SUNContext ctx) {
  std::vector<Method> m;
  m.push_back({"coscad RK45, events", true, true, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return coscad_rk45(q, t, true, s);
               }});
  m.push_back({"coscad RK45, no events", true, false, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return coscad_rk45(q, t, false, s);
               }});
  m.push_back({"coscad DOP853, events", true, true, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return coscad_dop853(q, t, true, s);
               }});
  m.push_back({"coscad DOP853, no events", true, false, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return coscad_dop853(q, t, false, s);
               }});
  m.push_back({"odeint dopri5, vector", false, false, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return odeint_run<std::vector<double>>(q, t, OdeintStepper::kDopri5Dense, s);
               }});
  if (p.n == 14) {
    m.push_back({"odeint dopri5, array", false, false, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                   return odeint_run<std::array<double, 14>>(q, t, OdeintStepper::kDopri5Dense, s);
                 }});
  }
  m.push_back({"odeint fehlberg78", false, false, [](const Problem& q, Tolerance t, std::vector<double>& s) {
                 return odeint_run<std::vector<double>>(q, t, OdeintStepper::kFehlberg78Controlled, s);
               }});
  const std::array<std::pair<const char*, ARKODE_ERKTableID>, 3> tables = {{
      {"ARKODE DP5", ARKODE_DORMAND_PRINCE_7_4_5},
      {"ARKODE Verner 8", ARKODE_VERNER_8_5_6},
      {"ARKODE Fehlberg 8", ARKODE_FEHLBERG_13_7_8},
  }};
  for (const auto& [name, table] : tables) {
    m.push_back({name, false, false, [table, ctx](const Problem& q, Tolerance t, std::vector<double>& s) {
                   return arkode_run(q, t, table, ctx, s);
                 }});
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  coscad::keep_freed_memory();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows when the output is a file
  bool quick = false, sweep = false;
  int repeats = 21;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--sweep") {
      sweep = true;
    } else if (a == "--repeats") {
      if (i + 1 >= argc) bad_input("--repeats", "an integer 1..1000", "");
      const std::string v = argv[++i];
      char* end = nullptr;
      const long r = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || r < 1 || r > 1000) bad_input("--repeats", "an integer 1..1000", v);
      repeats = static_cast<int>(r);
    } else {
      bad_input("argument", "--quick, --sweep or --repeats N", a);
    }
  }
  if (quick) repeats = 1;
  const double match_factor = quick ? kQuickMatchFactor : kMatchFactor;

  coscad::Case c;
  coscad::apply_assignment(c, "solver.method=rk45");
  if (quick) coscad::apply_assignment(c, "cycles=1");
  const coscad::Setup setup = coscad::resolve(c);
  const CamFollowerSystem& system = *setup.system;
  const double dt_out = c.solver.output_step_deg * std::numbers::pi / 180.0 / system.derived().omega_rad_per_s;
  const auto intervals = static_cast<std::size_t>(std::lround(360.0 / c.solver.output_step_deg)) *
                         static_cast<std::size_t>(c.cycles);
  const Problem p{system, coscad::uniform_grid(0.0, dt_out, intervals), static_cast<double>(intervals) * dt_out,
                  c.solver.atol / c.solver.rtol, c.solver.rk45_beta, system.size()};
  std::vector<double> states(p.grid.size() * p.n);
  const SundialsContext sundials;
  const std::vector<Method> methods = all_methods(p, sundials.ctx);
  const Method& rk45 = methods[0];
  auto find = [&](const std::string& name) -> const Method& {
    for (const Method& m : methods) {
      if (m.name == name) return m;
    }
    throw std::logic_error("no method " + name);
  };

  // The reference, its checks, the target.
  coscad_rk45(p, tolerance(p, kReferenceTau), true, states);
  const std::vector<double> ref_force = contact_forces(p, states);
  const double peak_force = *std::max_element(ref_force.begin(), ref_force.end());
  const Trial target_trial = trial(rk45, p, kTargetTau, ref_force, states);
  const double target = target_trial.error.rms_N;
  std::printf("peer_compiled: the basic case (%s, %g rpm, %d cycles, %zu states), output grid %g deg (%zu times)%s\n",
              c.model.program.motion.c_str(), c.model.speed_rpm, c.cycles, p.n, c.solver.output_step_deg,
              p.grid.size(), quick ? ", --quick (a smoke run, not a measurement)" : "");
  std::printf("tolerance tau: rtol = tau, atol = %g tau (the case's ratio); error E = RMS over the grid of "
              "F_c - F_c,ref [N] (peak F_c %.1f N)\n",
              p.atol_per_rtol, peak_force);
  std::printf("reference: coscad RK45 with events at tau = %g; its distance E to\n", kReferenceTau);
  for (const char* name : {"coscad RK45, events", "odeint dopri5, vector", "ARKODE Verner 8"}) {
    const Trial t = trial(find(name), p, kCheckTau, ref_force, states);
    std::printf("  %-22s at tau = %g: %.3g N (%.2f of the target)%s\n", name, kCheckTau, t.error.rms_N,
                t.error.rms_N / target, t.failure.empty() ? "" : (" failed: " + t.failure).c_str());
  }
  std::printf("target E = %.4g N (max %.4g N): coscad RK45 with events at tau = %g, %zu events located "
              "(friction reversals); the peers integrate straight through them\n",
              target, target_trial.error.max_N, kTargetTau, target_trial.run.events);

  if (sweep) {
    std::printf("\nsweep: E [N] / rhs evaluations per tau\n%-24s", "method");
    std::vector<double> taus;
    for (int k = 12; k <= 24; ++k) taus.push_back(std::pow(10.0, -0.5 * k));
    for (double tau : taus) std::printf(" %-17.3g", tau);
    std::printf("\n");
    for (const Method& m : methods) {
      std::printf("%-24s", m.name.c_str());
      for (double tau : taus) {
        const Trial t = trial(m, p, tau, ref_force, states);
        if (!t.failure.empty()) {
          std::printf(" %-17s", "failed");
        } else {
          std::printf(" %-8.2g%9s", t.error.rms_N, format_count(t.run.rhs_evaluations).c_str());
        }
      }
      std::printf("\n");
    }
  }

  std::vector<Matched> matched(methods.size());
  matched[0] = {target_trial, true};
  for (std::size_t i = 1; i < methods.size(); ++i) {
    matched[i] = match_error(methods[i], p, target, match_factor, ref_force, states);
  }
  std::vector<Timed> timed(methods.size());
  {
    std::vector<double> t0;
    for (int i = 0; i < repeats; ++i) t0.push_back(rk45.run(p, tolerance(p, kTargetTau), states).cpu_s);
    timed[0] = {median(t0), 1.0};
  }
  for (std::size_t i = 1; i < methods.size(); ++i) {
    if (!matched[i].trial.failure.empty()) continue;
    timed[i] = time_pairs(p, rk45, kTargetTau, methods[i], matched[i].trial.tau, repeats, states);
  }

  std::printf("\nmatched error: each method's tau by bisection in log tau until E is within a factor %g of the "
              "target\n",
              match_factor);
  std::printf("%-24s %-8s %-9s %-10s %-8s %-10s %-11s %-9s %s\n", "method", "events", "tau", "E [N]", "E/target",
              "max [N]", "rhs evals", "CPU [ms]", "time / coscad RK45");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const Trial& t = matched[i].trial;
    if (!t.failure.empty()) {
      std::printf("%-24s failed at tau = %.3g: %s\n", methods[i].name.c_str(), t.tau, t.failure.c_str());
      continue;
    }
    std::printf("%-24s %-8s %-9.3g %-10.3g %-8.2f %-10.3g %-11s %-9.2f %.2f%s\n", methods[i].name.c_str(),
                methods[i].events ? "located" : "through", t.tau, t.error.rms_N, t.error.rms_N / target,
                t.error.max_N, format_count(t.run.rhs_evaluations).c_str(), 1e3 * timed[i].time_s, timed[i].ratio,
                matched[i].within ? "" : "  (error not matched)");
  }

  // X: the fastest peer against coscad's fastest method with events, both
  // at matched error.
  std::size_t best_peer = methods.size(), best_coscad = 0, best_coscad_any = 0;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (!matched[i].trial.failure.empty() || !matched[i].within) continue;
    if (!methods[i].coscad) {
      if (best_peer == methods.size() || timed[i].ratio < timed[best_peer].ratio) best_peer = i;
    } else {
      if (methods[i].events && timed[i].ratio < timed[best_coscad].ratio) best_coscad = i;
      if (timed[i].ratio < timed[best_coscad_any].ratio) best_coscad_any = i;
    }
  }
  std::printf("\nCPU time of the thread per run, medians of %d alternating pairs; the machine may be loaded, the "
              "ratios are the measurement\n",
              repeats);
  if (best_peer == methods.size()) {
    std::printf("no peer matched the target error\n");
    return 1;
  }
  if (best_coscad_any != best_coscad) {
    std::printf("coscad's fastest without events: %s, %.2f of coscad RK45 with events\n",
                methods[best_coscad_any].name.c_str(), timed[best_coscad_any].ratio);
  }
  const Timed final_pairs = time_pairs(p, methods[best_coscad], matched[best_coscad].trial.tau, methods[best_peer],
                                       matched[best_peer].trial.tau, repeats, states);
  std::printf("fastest peer at matched error: %s; coscad's fastest method with events: %s; final series of %d "
              "pairs between them\n",
              methods[best_peer].name.c_str(), methods[best_coscad].name.c_str(), repeats);
  // What X is made of: right-hand sides, and time per right-hand side
  // (stepper, dense output and events included).
  const Run& rc = matched[best_coscad].trial.run;
  const Run& rp = matched[best_peer].trial.run;
  auto ns_per_rhs = [](const Timed& t, const Run& r) { return 1e9 * t.time_s / static_cast<double>(r.rhs_evaluations); };
  std::printf("X is about %.2f fewer right-hand sides (%s against %s) x %.2f cost per right-hand side (%.0f ns against %.0f "
              "ns, stepper included)\n",
              static_cast<double>(rp.rhs_evaluations) / static_cast<double>(rc.rhs_evaluations),
              format_count(rc.rhs_evaluations).c_str(), format_count(rp.rhs_evaluations).c_str(),
              ns_per_rhs(timed[best_peer], rp) / ns_per_rhs(timed[best_coscad], rc),
              ns_per_rhs(timed[best_coscad], rc), ns_per_rhs(timed[best_peer], rp));
  std::printf("speedup_vs_best_peer: %.3g\n", final_pairs.ratio);
  return 0;
}
