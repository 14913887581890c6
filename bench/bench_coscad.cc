// coscad's speed, measured (never asserted in tests):
//   right_hand_side      one evaluation of the 7-DOF model on the rise
//   right_hand_side_chained  the same, each evaluation's cam angle depending on
//                        the previous result (as the stages of a Runge-Kutta step
//                        do): the latency of one evaluation, not the throughput
//   rk4_bare_rhs         the right-hand sides one RK4 cycle needs, called bare
//   cycle/<solver>       one cam cycle (third of three reported) per solver,
//                        per simulated cycle
//   seven_motion_table   Tables 6.2-6.3: seven three-cycle RK4 runs
//   cvode_law/<motion>   CVODE (BDF, rtol 1e-8, atol 1e-12, the defaults) on
//                        the basic case with each of the seven laws, three
//                        cycles, the engine's grid and events; counters give
//                        its steps, right-hand sides (with the Jacobian's) and
//                        Jacobian evaluations. cvode_law/offset_follower is
//                        cycloidal with cam.offset_m = 0.005 (friction on
//                        every dwell). The claim "parabolic and simple
//                        harmonic within 3 times cycloidal" is read here.
//                        The *_cvode_dq runs use CVODE's own difference
//                        quotient instead of the mode-frozen Jacobian.
//   montecarlo/<n>       n lift-error realisations of the basic case, every core
//   simulate_vs_rhs      the basic case's simulate_case over 43,200 bare
//                        right-hand sides timed in the same run (counter
//                        rhs_multiple; target <= 1.5)
//   cam_geometry/<lift>  the cuttable-cam scan simulate runs first
//                        (analyse_cam_geometry) on the basic case's ideal
//                        program or one machined lift (lift_error.mode =
//                        simulated); counter points: lift evaluations.
//                        cam_geometry_exhaustive/<lift>: the every-0.01-degree
//                        reference scan it replaces
// The RK4 overhead over bare right-hand sides is cycle/rk4 (per cycle) over
// rk4_bare_rhs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/case_keys.h"
#include "engine/montecarlo.h"
#include "engine/process_memory.h"
#include "engine/run.h"
#include "solvers/cvode_integrator.h"
#include "reference/cam_follower_system.h"
#include "reference/cam_geometry.h"
#include "reference/motion/motion_law.h"

namespace {

void right_hand_side(benchmark::State& state) {
  const coscad::CamFollowerSystem sys(coscad::thesis_basic_parameters());
  std::vector<double> x = sys.initial_state(), dx(sys.size());
  x[0] = 1.0;  // on the rise, so the contact and friction terms are active
  for (auto _ : state) {
    sys.rhs(0.0, x, dx);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(right_hand_side);

void right_hand_side_chained(benchmark::State& state) {
  const coscad::CamFollowerSystem sys(coscad::thesis_basic_parameters());
  std::vector<double> x = sys.initial_state(), dx(sys.size());
  const std::size_t accel = sys.degrees_of_freedom();  // theta_c'' in dx
  for (auto _ : state) {
    // 1 rad (on the rise) plus a term that is zero but must wait for dx.
    x[0] = 1.0 + 1e-300 * dx[accel];
    sys.rhs(0.0, x, dx);
  }
  benchmark::DoNotOptimize(dx.data());
}
BENCHMARK(right_hand_side_chained);

void rk4_bare_rhs(benchmark::State& state) {
  // 3600 steps x 4 evaluations: one cycle of RK4 at 0.1 degree, without the
  // stepper's vector arithmetic or the output.
  const coscad::CamFollowerSystem sys(coscad::thesis_basic_parameters());
  std::vector<double> x = sys.initial_state(), dx(sys.size());
  for (auto _ : state) {
    for (int i = 0; i < 4 * 3600; ++i) {
      x[0] = 1e-3 * (i % 3600);
      sys.rhs(0.0, x, dx);
    }
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(rk4_bare_rhs)->Unit(benchmark::kMillisecond);

void cycle(benchmark::State& state, const char* method) {
  coscad::Case c;
  coscad::apply_assignment(c, std::string("solver.method=") + method);
  for (auto _ : state) benchmark::DoNotOptimize(coscad::simulate_case(c).criteria);
  // Three cycles are simulated per iteration: cycles per second.
  state.counters["cycles"] = benchmark::Counter(3.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(cycle, rk4, "rk4")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cycle, rk45, "rk45")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cycle, cvode, "cvode")->Unit(benchmark::kMillisecond);

// The basic case's whole simulate (RK4, 0.1 degree, three cycles: 43,200
// right-hand sides, the resolution step, the cam check, the recorder and
// the criteria) as a multiple of 43,200 bare right-hand sides timed in the
// same process: counter rhs_multiple. The setup issue's target is at most
// 1.5 (docs/performance.md, "simulate against its right-hand sides").
void simulate_vs_rhs(benchmark::State& state) {
  const coscad::Case c;
  const coscad::CamFollowerSystem sys(coscad::thesis_basic_parameters());
  std::vector<double> x = sys.initial_state(), dx(sys.size());
  constexpr int kRhs = 43'200;
  // The bare evaluations on the rise, as right_hand_side times them; the
  // best of several rounds, as Google Benchmark's minimum would be.
  double rhs_s = 1e30;
  for (int round = 0; round < 20; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kRhs; ++i) {
      x[0] = 1.0;
      sys.rhs(0.0, x, dx);
      benchmark::DoNotOptimize(dx.data());
    }
    rhs_s = std::min(rhs_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  double best = 1e30;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(coscad::simulate_case(c).criteria);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  state.counters["rhs_ns"] = rhs_s / kRhs * 1e9;
  state.counters["rhs_multiple"] = best / rhs_s;
}
BENCHMARK(simulate_vs_rhs)->Unit(benchmark::kMillisecond);

void seven_motion_table(benchmark::State& state) {
  for (auto _ : state) {
    for (std::string_view m : coscad::thesis_motion_names()) {
      coscad::Case c;
      coscad::apply_assignment(c, "program.motion=" + std::string(m));
      benchmark::DoNotOptimize(coscad::simulate_case(c).criteria);
    }
  }
}
BENCHMARK(seven_motion_table)->Unit(benchmark::kMillisecond);

// The engine's CVODE run (engine/run.cc: simulate_case) without the
// recorder: the same system, initial state, grid (the third cycle at
// solver.output_step_deg), events and options.
coscad::CvodeStats cvode_run(const coscad::Case& c, bool frozen_mode_jacobian) {
  const coscad::CamFollowerSystem sys(c.model);
  const double dt_out = c.solver.output_step_deg * std::numbers::pi / 180.0 / sys.derived().omega_rad_per_s;
  const std::size_t per_cycle = static_cast<std::size_t>(std::lround(360.0 / c.solver.output_step_deg));
  const std::size_t total = per_cycle * static_cast<std::size_t>(c.cycles), first = total - per_cycle;
  std::vector<double> grid(per_cycle);
  for (std::size_t k = 0; k < per_cycle; ++k) grid[k] = static_cast<double>(first + k) * dt_out;
  coscad::CvodeOptions o;
  o.rtol = c.solver.rtol;
  o.atol = c.solver.atol;
  o.frozen_mode_jacobian = frozen_mode_jacobian;
  std::vector<double> x = sys.initial_state();
  double sink = 0.0;
  const coscad::CvodeStats s = coscad::CvodeIntegrator(o).integrate(
      sys, x, 0.0, static_cast<double>(total) * dt_out, grid,
      [&](double, std::span<const double> u) { sink += u[3]; }, sys,
      [](double, std::span<double>, std::size_t, int) {});
  benchmark::DoNotOptimize(sink);
  return s;
}

void cvode_law(benchmark::State& state, std::vector<std::string> assignments, bool frozen_mode_jacobian = true) {
  coscad::Case c;
  coscad::apply_assignment(c, "solver.method=cvode");
  for (const std::string& a : assignments) coscad::apply_assignment(c, a);
  coscad::CvodeStats s;
  for (auto _ : state) s = cvode_run(c, frozen_mode_jacobian);
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs"] = static_cast<double>(s.rhs_evaluations);
  state.counters["jacobians"] = static_cast<double>(s.jacobian_evaluations);
  state.counters["events"] = static_cast<double>(s.events_located);
}
BENCHMARK_CAPTURE(cvode_law, cycloidal, {"program.motion=cycloidal"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, parabolic, {"program.motion=parabolic"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, simple_harmonic, {"program.motion=simple_harmonic"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, modified_trapezoidal, {"program.motion=modified_trapezoidal"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, polynomial_345, {"program.motion=polynomial_345"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, polynomial_4567, {"program.motion=polynomial_4567"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, modified_sine, {"program.motion=modified_sine"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, offset_follower, {"cam.offset_m=0.005"})->Unit(benchmark::kMillisecond);
// CVODE's own difference-quotient Jacobian instead of the mode-frozen one.
BENCHMARK_CAPTURE(cvode_law, cycloidal_cvode_dq, {"program.motion=cycloidal"}, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, parabolic_cvode_dq, {"program.motion=parabolic"}, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cvode_law, offset_follower_cvode_dq, {"cam.offset_m=0.005"}, false)
    ->Unit(benchmark::kMillisecond);

void montecarlo(benchmark::State& state) {
  coscad::Case c;
  coscad::apply_assignment(c, "lift_error.mode=simulated");
  coscad::MonteCarloOptions o;
  o.samples = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(coscad::montecarlo_samples(c, o));
}
BENCHMARK(montecarlo)->Arg(200)->Arg(1000)->Unit(benchmark::kSecond)->Iterations(1);

void cam_geometry_scan(benchmark::State& state, bool machined, bool exhaustive) {
  coscad::Case c;
  if (machined) coscad::apply_assignment(c, "lift_error.mode=simulated");
  const coscad::Setup setup = coscad::resolve(c);
  const coscad::CamProgram& program = *setup.program;
  const coscad::CamGeometry g = coscad::make_cam_geometry(c.model.cam);
  const coscad::LiftProfile& lift = setup.machined_lift();
  coscad::CamGeometryReport r;
  for (auto _ : state) {
    r = exhaustive ? coscad::analyse_cam_geometry_exhaustive(g, lift, program)
                   : coscad::analyse_cam_geometry(g, lift, program);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(r.points_evaluated);
}
void cam_geometry(benchmark::State& state, bool machined) { cam_geometry_scan(state, machined, false); }
void cam_geometry_exhaustive(benchmark::State& state, bool machined) { cam_geometry_scan(state, machined, true); }
BENCHMARK_CAPTURE(cam_geometry, ideal, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(cam_geometry, machined, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(cam_geometry_exhaustive, ideal, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(cam_geometry_exhaustive, machined, true)->Unit(benchmark::kMicrosecond);

}  // namespace

// BENCHMARK_MAIN, with the CLI's memory policy (engine/process_memory.h), so
// an iteration costs what a run in `coscad` costs.
int main(int argc, char** argv) {
  coscad::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// smoothing_spline/<fit>_<points>: one Reinsch smoothing-spline fit
// (reference/smoothing_spline.h) of a lift-error-like record, the constraint
// active (SM = the number of points): natural and rest-to-rest on 361 knots
// (half-degree steps over 180 degrees), periodic on 720 (one revolution).
#include <random>

#include "reference/smoothing_spline.h"

namespace {

struct SplineData {
  std::vector<double> x, y, dy;
};

SplineData spline_data(int points, double span_deg) {
  SplineData d;
  std::mt19937_64 rng(1967);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < points; ++i) {
    const double deg = span_deg * i / points;
    d.x.push_back(deg);
    d.dy.push_back(deg < 30.0 || deg > 330.0 ? 0.02e-6 : 0.762e-6);
    d.y.push_back(2e-6 * std::sin(deg * std::numbers::pi / 90.0) + d.dy.back() * noise(rng));
  }
  return d;
}

void smoothing_spline_natural(benchmark::State& state) {
  const SplineData d = spline_data(361, 180.0);
  for (auto _ : state) benchmark::DoNotOptimize(coscad::SmoothingSpline::fit(d.x, d.y, d.dy, 361.0));
}
BENCHMARK(smoothing_spline_natural)->Name("smoothing_spline/natural_361");

void smoothing_spline_periodic(benchmark::State& state) {
  const SplineData d = spline_data(720, 360.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(coscad::SmoothingSpline::fit_periodic(d.x, d.y, d.dy, 720.0, 360.0));
  }
}
BENCHMARK(smoothing_spline_periodic)->Name("smoothing_spline/periodic_720");

void smoothing_spline_at_rest(benchmark::State& state) {
  const SplineData d = spline_data(361, 180.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(coscad::SmoothingSpline::fit_at_rest(d.x, d.y, d.dy, 361.0, d.y.front(), d.y.back()));
  }
}
BENCHMARK(smoothing_spline_at_rest)->Name("smoothing_spline/at_rest_361");

}  // namespace
