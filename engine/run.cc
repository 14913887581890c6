#include "engine/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <type_traits>

#include "engine/cancel.h"
#include "engine/case_keys.h"
#include "engine/flights.h"
#include "reference/input_error.h"
#include "reference/rigid_kinematics.h"
#include "reference/cam_follower_system.h"
#include "reference/reduced_follower_system.h"
#include "reference/modal_analysis.h"
#include "reference/return_spring.h"
#include "solvers/cvode_integrator.h"
#include "solvers/dop853_integrator.h"
#include "solvers/rk45_integrator.h"
#include "solvers/rk4_integrator.h"

namespace coscad {

namespace {

std::string state_text(std::span<const double> x) {
  std::string s = "[";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + format_readable(x[i]);
  return s + "]";
}

// What the results record of a model's state, and where its events are:
// the full model's state as it is, a reduced model's in the full model's
// order (ReducedFollowerSystem::full_state), so that the trace's columns and
// the flights read both alike.
std::size_t recorded_state_size(const CamFollowerSystem& s) { return s.size(); }
std::size_t recorded_state_size(const ReducedFollowerSystem&) { return ReducedFollowerSystem::kFullStateSize; }
void record_state(const CamFollowerSystem&, double, std::span<const double> x, std::vector<double>& out) {
  out.insert(out.end(), x.begin(), x.end());
}
void record_state(const ReducedFollowerSystem& s, double t, std::span<const double> x, std::vector<double>& out) {
  double full[ReducedFollowerSystem::kFullStateSize];
  s.full_state(t, x, full);
  out.insert(out.end(), std::begin(full), std::end(full));
}
// The cam angle theta_c [rad] and the closing velocity d(s + y1 - y2)/dt at
// an event.
double event_cam_angle(const CamFollowerSystem&, double, std::span<const double> x) { return x[0]; }
double event_cam_angle(const ReducedFollowerSystem& s, double t, std::span<const double>) { return s.cam_angle(t); }
double event_closing_velocity(const CamFollowerSystem& s, double, std::span<const double> x) {
  // s'(theta) theta' + y1' - y2'.
  const std::size_t n = s.degrees_of_freedom();
  return s.lift().at(x[0]).ds * x[n] + x[n + 1] - x[n + 2];
}
double event_closing_velocity(const ReducedFollowerSystem& s, double t, std::span<const double> x) {
  return s.closing_velocity(t, x);
}

// Collects the reported cycle and the events, and stops a run whose state
// turns non-finite, naming the time, cam angle, index and last good values.
template <class System>
class Recorder {
 public:
  Recorder(const System& system, SimulationResult& r, double t_first)
      : system_(system), r_(r), t_first_(t_first), last_good_(system.size()) {}

  void sample(double t, std::span<const double> x) {
    check_finite(t, x);
    r_.cycle.push_back(system_.sample(t, x));
    record_state(system_, t, x, r_.states);
  }

  // Every RK4 step and every output point: also where a cancelled run
  // stops (engine/cancel.h).
  void check_finite(double t, std::span<const double> x) {
    throw_if_cancelled();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!std::isfinite(x[i])) {
        throw SolverFailure("solver " + to_string(r_.resolved.solver.method) + ": state " + std::to_string(i) +
                                " is not finite at t = " + format_readable(t) + " s (nominal cam angle " +
                                format_readable(cam_angle_deg(t)) + " deg); last good state " + state_text(last_good_),
                            t, cam_angle_deg(t), good_ ? last_good_ : std::vector<double>{});
      }
    }
    last_good_.assign(x.begin(), x.end());
    last_good_t_ = t;
    good_ = true;
  }

  const std::vector<double>& last_good() const { return last_good_; }

  // A failure inside a step: its message, with the last good state's time,
  // cam angle and values when there is one.
  SolverFailure failure(const std::string& message) const {
    if (!good_) return SolverFailure(message);
    return SolverFailure(message, last_good_t_, cam_angle_deg(last_good_t_), last_good_);
  }

  void event(double t, std::span<const double> x, std::size_t k, int direction) {
    ++r_.events_located;
    if (t < t_first_) return;
    if (k == System::kLiftDiscontinuityEvent) return;  // a restart, not a result
    const char* kind = k == System::kFrictionEvent ? "friction_reversal"
                       : direction < 0                       ? "lift_off"
                                                             : "recontact";
    const double deg = 180.0 / std::numbers::pi;
    const double drive = std::fmod(system_.derived().omega_rad_per_s * t * deg, 360.0);
    const double theta = event_cam_angle(system_, t, x);
    const double closing = event_closing_velocity(system_, t, x);
    r_.events.push_back({kind, t, wrap_angle(theta) * deg, system_.program().segment_index(theta), drive, closing});
  }

 private:
  const System& system_;
  SimulationResult& r_;
  double cam_angle_deg(double t) const { return t * system_.derived().omega_rad_per_s * 180.0 / std::numbers::pi; }

  double t_first_;
  std::vector<double> last_good_;
  double last_good_t_ = 0.0;
  bool good_ = false;
};

template <class System>
void run_rk4(const Case& c, const System& system, Recorder<System>& rec, SimulationResult& r,
             std::size_t first_output, std::size_t total_outputs) {
  const double omega = system.derived().omega_rad_per_s;
  const double dt = c.solver.step_deg * std::numbers::pi / 180.0 / omega;
  const std::size_t per_output = static_cast<std::size_t>(std::lround(c.solver.output_step_deg / c.solver.step_deg));
  const std::size_t n = system.degrees_of_freedom();
  Rk4Options o;
  o.step = dt;
  // RK4 does not locate events: a sign change of g between two steps is
  // placed by linear interpolation of g (grid resolution), for the contact
  // and the friction (not the lift's breaks, which RK4 steps across); the
  // event state is the step's end with theta_c moved back to the event time
  // by theta_c' (docs/model.md section 11.2).
  o.located_events = System::kLiftDiscontinuityEvent;
  o.check_finite = false;  // the recorder names the time, cam angle and last good state
  o.event_state = [n](const Rk4EventPoint& p, std::span<double> xe) {
    std::copy(p.state_end.begin(), p.state_end.end(), xe.begin());
    // A reduced model's cam angle is w t, not a state.
    if constexpr (std::is_same_v<System, CamFollowerSystem>) {
      xe[0] = xe[0] - (1.0 - p.fraction) * (p.t_end - p.t_begin) * p.state_end[n];
    }
  };
  // The output grid on the step times themselves (t from the step count).
  std::vector<double> grid;
  grid.reserve(total_outputs - first_output);
  for (std::size_t out = first_output; out < total_outputs; ++out) {
    grid.push_back(static_cast<double>(out * per_output) * dt);
  }
  const double t_end = static_cast<double>(total_outputs * per_output) * dt;
  std::vector<double> x = system.initial_state();
  auto observer = [&](double t, std::span<const double> state) { rec.sample(t, state); };
  auto on_event = [&](double t, std::span<double> state, std::size_t k, int direction) {
    rec.event(t, state, k, direction);
  };
  auto step_end = [&](double t, std::span<const double> state) { rec.check_finite(t, state); };
  try {
    r.stats = Rk4Integrator(o).integrate(system, x, 0.0, t_end, grid, observer, system, on_event, step_end);
  } catch (const InputError& e) {
    // The recorder sees only step ends: a stage state that overflowed
    // within a step reaches the model first (a lift-error spline refuses a
    // non-finite cam angle). That is the run diverging, not bad input.
    throw rec.failure("solver rk4: a stage state is not finite (" + std::string(e.what()) +
                      "); last good state " + state_text(rec.last_good()));
  }
}

constexpr std::size_t kExplicitMaxSteps = 100'000'000;  // the explicit methods' max_steps

// The case's tolerances for an explicit Runge-Kutta integrator (rk45,
// dop853), with room for the longest runs' step counts.
template <class Options>
Options explicit_rk_options(const SolverSettings& s) {
  Options o;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_steps = kExplicitMaxSteps;
  return o;
}

// The dynamics of one model over the case's cycles into r: the reported
// cycle, its states, the events and the solver's work.
template <class System>
void run_dynamics(const Case& c, const System& system, SimulationResult& r) {
  const double omega = system.derived().omega_rad_per_s;
    r.state_size = recorded_state_size(system);
    const double dt_out = c.solver.output_step_deg * std::numbers::pi / 180.0 / omega;
    const std::size_t per_cycle = static_cast<std::size_t>(std::lround(360.0 / c.solver.output_step_deg));
    const std::size_t total = per_cycle * static_cast<std::size_t>(c.cycles);
    const std::size_t first = total - per_cycle;
    // Output grid points first .. total - 1: one full cycle, its end (the
    // next cycle's start) excluded.
    r.cycle.reserve(per_cycle);
    r.states.reserve(per_cycle * r.state_size);
    Recorder<System> rec(system, r, static_cast<double>(first) * dt_out);
    if (c.solver.method == SolverMethod::rk4) {
      run_rk4(c, system, rec, r, first, total);
    } else {
      std::vector<double> grid(per_cycle);
      for (std::size_t k = 0; k < per_cycle; ++k) grid[k] = static_cast<double>(first + k) * dt_out;
      const double t_end = static_cast<double>(total) * dt_out;
      std::vector<double> x = system.initial_state();
      auto observer = [&](double t, std::span<const double> state) { rec.sample(t, state); };
      auto on_event = [&](double t, std::span<double> state, std::size_t k, int direction) {
        rec.event(t, state, k, direction);
      };
      try {
        if (c.solver.method == SolverMethod::rk45) {
          Rk45Options o = explicit_rk_options<Rk45Options>(c.solver);
          o.beta = c.solver.rk45_beta;
          r.stats = Rk45Integrator(o).integrate(system, x, 0.0, t_end, grid, observer, system, on_event);
        } else if (c.solver.method == SolverMethod::dop853) {
          const Dop853Options o = explicit_rk_options<Dop853Options>(c.solver);
          r.stats = Dop853Integrator(o).integrate(system, x, 0.0, t_end, grid, observer, system, on_event);
        } else {
          CvodeOptions o;
          o.method = c.solver.cvode_method;
          o.rtol = c.solver.rtol;
          o.atol = c.solver.atol;
          if constexpr (std::is_same_v<System, ReducedFollowerSystem>) {
            // A reduced model starts at rest in its static equilibrium with
            // dx/dt = 0 (its state holds no cam angle that moves at w):
            // CVODE's first step, scaled on dx/dt, would cross the whole run
            // unchecked. Its steps are bounded by the output interval.
            o.max_step = dt_out;
          }
          r.stats = CvodeIntegrator(o).integrate(system, x, 0.0, t_end, grid, observer, system, on_event);
        }
      } catch (const SolverFailure&) {
        throw;
      } catch (const std::runtime_error& e) {
        throw rec.failure("solver " + to_string(c.solver.method) + ": " + e.what());
      }
    }
}

// An explicit method's step is bounded by its stability on the stiffest
// mode whatever the tolerance: |lambda| h within the stability region,
// which meets the imaginary and the negative real axis within these bounds
// (DOPRI5 about 3.3, DOP853 about 6; taken generously, so that the count
// is a lower bound). |lambda| >= w for every mode (= w for zeta <= 1).
constexpr double kRk45StabilityBound = 3.5;
constexpr double kDop853StabilityBound = 6.5;
// An undamped stiff mode (modal damping ratio under kUndampedRatio) never
// decays from what the contact's switches excite, so the error control
// resolves it: rk45 and dop853 then take about 1.7-1.9 step attempts per
// radian of the mode (measured: K_f = 1e10 and 1e13, all damping 0; a
// roller of 1e-6 kg on K_f = 1e13). 0.3 per radian is below every one.
constexpr double kUndampedRatio = 1e-3;
constexpr double kUndampedStepsPerRadian = 0.3;

// The stiff limit (issue: every damping 0, stiffnesses at the top of their
// ranges): an rk45 or dop853 run that cannot finish within max_steps on its
// stiffest mode stops at once, before integrating, naming the mode, its
// frequency and damping and what to set.
void check_explicit_step_budget(const Case& c, const CamFollowerSystem& system) {
  if (c.solver.method != SolverMethod::rk45 && c.solver.method != SolverMethod::dop853) return;
  struct Candidate {
    double w, zeta;
    std::string name, stiffness_key, damping_key;
  };
  const CamFollowerParameters& p = system.parameters();
  const DerivedProperties& d = system.derived();
  const double k_sf = p.camshaft.torsional_stiffness_N_m_per_rad;
  Candidate worst{std::sqrt(k_sf / d.total_inertia_kg_m2),
                  (p.camshaft.torsional_damping_N_m_s_per_rad + p.camshaft.bearing_damping_N_m_s_per_rad) /
                      (2.0 * std::sqrt(k_sf * d.total_inertia_kg_m2)),
                  "the torsional mode of the camshaft", "camshaft.torsional_stiffness_N_m_per_rad",
                  "camshaft.torsional_damping_N_m_s_per_rad"};
  static const char* names[] = {"the camshaft's transverse mode (y1)", "the roller's mode (y2, between K_h and K_f)",
                                "the follower's mode (y3)", "a surge mode of the spring (y4)",
                                "a surge mode of the spring (y5)", "a surge mode of the spring (y6)"};
  for (const TranslationalMode& m : translational_modes(system)) {
    if (m.frequency_rad_per_s <= worst.w) continue;
    const std::size_t i = m.dominant;
    worst = {m.frequency_rad_per_s, m.damping_ratio, names[std::min<std::size_t>(i, 5)],
             i == 0 ? "camshaft.transverse_stiffness_N_per_m"
                    : (i <= 2 ? "follower.stiffness_N_per_m" : "spring.stiffness_N_per_m"),
             i == 0 ? "camshaft.transverse_damping_N_s_per_m" : (i <= 1 ? "follower.damping_ratio" : "spring.damping_ratio")};
  }
  const double bound = c.solver.method == SolverMethod::rk45 ? kRk45StabilityBound : kDop853StabilityBound;
  const double omega = d.omega_rad_per_s;
  const double t_end = 2.0 * std::numbers::pi * c.cycles / omega;
  const bool undamped = worst.zeta < kUndampedRatio;
  const double h_max = undamped ? 1.0 / (kUndampedStepsPerRadian * worst.w) : bound / worst.w;
  const double steps = t_end / h_max;
  if (steps <= static_cast<double>(kExplicitMaxSteps)) return;
  const double deg = 180.0 / std::numbers::pi;
  const double rk4_step_deg = 2.0 * std::numbers::sqrt2 / worst.w * omega * deg;
  const std::string method = to_string(c.solver.method);
  const std::string damping = undamped ? "undamped (damping ratio " + format_readable(worst.zeta) + ": set " +
                                             worst.damping_key + " > 0, or solver.method = cvode)"
                                       : "damping ratio " + format_readable(worst.zeta);
  throw SolverFailure("solver " + method + " cannot finish this case: its stiffest mode, " + worst.name + ", at " +
                      format_readable(worst.w) + " rad/s (" + format_readable(worst.w / (2.0 * std::numbers::pi)) +
                      " Hz), " + damping + ", bounds its step to about " + format_readable(h_max) + " s, at least " +
                      format_readable(steps) + " steps over " + std::to_string(c.cycles) +
                      " cycles, more than max_steps = " + std::to_string(kExplicitMaxSteps) +
                      "; set solver.method = cvode (implicit: the step is not bound by the stiff mode), or lower " +
                      worst.stiffness_key + " (rk4 would need solver.step_deg <= " + format_readable(rk4_step_deg) +
                      " deg, its stability limit 2.83 / w)");
}

}  // namespace

SimulationResult simulate_case(const Case& c) { return simulate(resolve(c)); }

SimulationResult simulate(const Setup& setup) {
  require_cuttable(setup);
  const Case& c = setup.resolved;
  const auto start = std::chrono::steady_clock::now();
  const Excitation& excitation = setup.excitation;
  const CamFollowerSystem& system = *setup.system;
  SimulationResult r;
  r.resolved = c;
  r.program = setup.program;
  r.warnings = setup.cam.warnings;
  r.derived = setup.reduced ? setup.reduced->derived() : system.derived();
  r.lift_error_knots = excitation.knots.angle_rad.size();
  r.table_fits = system.program().table_fits();
  r.program_warnings = system.program().warnings();
  const double omega = system.derived().omega_rad_per_s;

  if (c.analysis == Analysis::kinematic) {
    r.cycle = rigid_cycle(system, c.solver.output_step_deg);
  } else {
    if (setup.reduced) {
      run_dynamics(c, *setup.reduced, r);
    } else {
      check_explicit_step_budget(c, system);
      run_dynamics(c, system, r);
    }
  }
  r.criteria = compute_criteria(r.cycle, system.program(), omega);
  r.criteria.max_rate_of_deviation_mm_per_deg = excitation.max_rate_of_deviation_mm_per_deg;
  const std::string stress = contact_stress_warning(c, r.criteria.contact_stress_max_Pa, "contact stress");
  if (!stress.empty()) r.warnings.push_back(stress);
  r.flights = find_flights(r);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {

// A reduced model's modes on the lower dwell (phi = 0, K_h on the base
// circle), ascending [rad/s]: one_mass sqrt((K_h + K_rs) / m); two_mass the
// two of M_r on K_h and K_f, M_f on K_f and K_rs (docs/model.md section 18).
std::vector<double> reduced_modal_frequencies(const ReducedFollowerSystem& r) {
  const DerivedProperties& d = r.derived();
  const CamFollowerParameters& p = r.parameters();
  const double k_h = d.contact_stiffness_base_N_per_m, k_rs = p.spring.stiffness_N_per_m;
  if (r.kind() == ModelKind::one_mass) return {std::sqrt((k_h + k_rs) / r.valve_side_mass_kg())};
  const double k_f = p.follower.stiffness_N_per_m, m1 = r.cam_side_mass_kg(), m2 = r.valve_side_mass_kg();
  // det(K - w^2 M) = 0: m1 m2 w^4 - (m1 (k_f + k_rs) + m2 (k_h + k_f)) w^2 + (k_h + k_f)(k_f + k_rs) - k_f^2 = 0.
  const double a = m1 * m2, b = m1 * (k_f + k_rs) + m2 * (k_h + k_f);
  const double c = (k_h + k_f) * (k_f + k_rs) - k_f * k_f;
  const double root = std::sqrt(b * b - 4.0 * a * c);
  return {std::sqrt(2.0 * c / (b + root)), std::sqrt((b + root) / (2.0 * a))};
}

}  // namespace

std::string rk4_stability_warning(const Setup& s) {
  const Case& c = s.resolved;
  if (c.solver.method != SolverMethod::rk4 || c.analysis == Analysis::kinematic) return "";
  const CamFollowerSystem& system = *s.system;
  // A reduced model has no torsion and only its own modes.
  double w_max = s.reduced ? 0.0 : natural_frequencies(system).torsional_rad_per_s;
  for (double w : s.reduced ? reduced_modal_frequencies(*s.reduced) : translational_modal_frequencies(system)) {
    w_max = std::max(w_max, w);
  }
  const double h = c.solver.step_deg * std::numbers::pi / 180.0 / system.derived().omega_rad_per_s;
  // RK4's stability region meets the imaginary axis at 2 sqrt(2); lightly
  // damped modes sit close to that axis. Warn from 90 % of it.
  constexpr double kLimit = 2.0 * std::numbers::sqrt2;
  const double hw = h * w_max;
  if (hw < 0.9 * kLimit) return "";
  return "solver.step_deg = " + format_number(c.solver.step_deg) + " deg is a time step of " + format_readable(h) +
         " s; the stiffest mode (" + format_readable(w_max) + " rad/s) gives h w = " + format_readable(hw) +
         (hw >= kLimit ? ", beyond" : ", close to") + " RK4's stability limit 2.83: expect a diverging or badly damped run "
         "(a smaller step, or solver.method = rk45, dop853 or cvode)";
}

TheoryResult theory_case(const Case& c) { return theory(resolve(c)); }

TheoryResult theory(const Setup& s) {
  const CamFollowerSystem& system = *s.system;
  CamGeometryCheck geometry = s.cam;
  if (geometry.report.refused()) {
    geometry.warnings.insert(geometry.warnings.begin(),
                             undercut_message(make_cam_geometry(s.resolved.model.cam), geometry.report));
  }
  const RigidFollowerMargins rigid = rigid_follower_margins(system);
  const std::string stress =
      contact_stress_warning(s.resolved, rigid.contact_stress_max_Pa, "rigid-follower contact stress");
  if (!stress.empty()) geometry.warnings.push_back(stress);
  return {s.resolved,
          s.program,
          s.reduced ? s.reduced->derived() : system.derived(),
          theoretical_maxima(system),
          natural_frequencies(system),
          s.reduced ? reduced_modal_frequencies(*s.reduced) : translational_modal_frequencies(system),
          spring_chain_modal_frequencies(s.resolved.model.spring),
          spring_chain_closed_form_modes(s.resolved.model.spring),
          s.program->table_fits(),
          s.program->warnings(),
          geometry,
          segment_extrema(system),
          rigid};
}

std::string contact_stress_warning(const Case& c, const std::optional<AtAngle>& stress, const std::string& whose) {
  const std::optional<double>& allowable = c.model.cam.contact_allowable_stress_Pa;
  if (!allowable || !stress || !(stress->value > *allowable)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.4g Pa at cam angle %.2f deg", stress->value, stress->cam_angle_deg);
  return whose + " " + text + " exceeds cam.contact_allowable_stress_Pa = " + format_number(*allowable) +
         " Pa (Hertz line contact, docs/model.md section 12.2)";
}

}  // namespace coscad
