// The seven-degree-of-freedom cam-follower model (thesis 4.3-4.4, with the
// reconstructed torsional equation): docs/model.md sections 2 (coordinates),
// 4 (derived quantities), 7 (equations), 8 (initial state), 11.2 (events),
// and section 14 for the readings of the thesis behind them.
//
// Generalised coordinates (deviations from static equilibrium under preload):
//   q0 = theta_c  cam angle [rad]
//   q1 = y1       camshaft transverse [m]
//   q2 = y2       roller (M_r) [m]
//   q3 = y3       follower (M_f) [m]
//   q4..q6 = y4, y5, y6  return-spring masses M3, M2, M1 [m] (surge only)
// State x = (q, dq/dt): 14 values with surge, 8 without ("IRS = 0").
//
// Equations (SI):
//   I_c th'' = K_sf (w t - th) + C_sf (w - th') - C_b th' - T_c
//   M_c y1'' = -C_vs y1' - K_vs y1 - F_v + F_p
//   M_r y2'' = -C_f (y2' - y3') - K_f (y2 - y3) + F_v - F_p
//   M_f y3'' =  C_f (y2' - y3') + K_f (y2 - y3) - F_spring - F_w - F_cb
//   M3 y4'' = C4 (y3'-y4') + K4 (y3-y4) - C3 (y4'-y5') - K3 (y4-y5)
//   M2 y5'' = C3 (y4'-y5') + K3 (y4-y5) - C2 (y5'-y6') - K2 (y5-y6)
//   M1 y6'' = C2 (y5'-y6') + K2 (y5-y6) - C1 y6' - K1 y6
// with F_spring = C4 (y3'-y4') + K4 (y3-y4) (surge) or K_rs y3 + C_rs y3'
// (no surge, "IRS = 0": a massless spring, the follower mass M_f alone;
// spring.irs0_lumped_mass_fraction, default 0, adds that share of M_rs;
// docs/model.md section 7.4 and R10), and
//   F_v  = max(0, K_h(theta) cos^2(phi) (s + y1 - y2) + F_p)   (4.4, jump)
//   F_c  = F_v / cos(phi)                                        (4.5)
//   F_cb = C_cb F_c |sin phi| (2A + B)/B, opposing y3'           (4.15-4.17)
//          for |y3'| > v_stick; within the stick band |y3'| <= v_stick the
//          force that holds the follower, up to that bound (Karnopp, R36)
//   T_c  = F_v ds/dtheta                                         (power balance)
// s, ds, d2s of the machined lift at theta_c, phi its pressure angle,
// K_h from its profile curvature (4.8-4.11). F_v and F_c: docs/model.md
// section 7.1; F_cb 7.2; the torsional equation 7.5; T_c 7.6.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "reference/cam_program.h"
#include "reference/contact.h"
#include "reference/follower_forces.h"
#include "reference/kinematics.h"
#include "reference/parameters.h"
#include "reference/return_spring.h"

namespace coscad {

// Quantities fixed by the parameters, computed once.
struct DerivedProperties {
  double omega_rad_per_s;                  // drive speed
  CamGeometry geometry;
  ContactSpec contact;
  double contact_stiffness_base_N_per_m;   // K_h on the base circle
  double preload_N;                        // F_p (4.7)
  CamMassProperties cam;                   // the cam alone (A.6)
  double total_mass_kg;                    // M_c = cam + M_cs
  double total_inertia_kg_m2;              // I_c = cam + I_cs
  double follower_damping_N_s_per_m;       // C_f (4.13)
  double follower_mass_kg;                 // M_f, plus irs0_lumped_mass_fraction M_rs without surge (0)
  double friction_factor;                  // C_cb (2A + B)/B
  SpringChain chain;
};

// Everything the criteria and the CSV need at one instant.
struct SystemSample {
  double time_s;
  double cam_angle_rad;             // theta_c
  double cam_speed_rad_per_s;       // theta_c'
  std::size_t segment;              // index into the ideal program
  double theoretical_accel_m_per_s2;// s''_ideal(theta_c) w^2
  double follower_accel_m_per_s2;   // y3''
  double vertical_force_N;          // F_v
  double contact_force_N;           // F_c
  double pressure_angle_rad;        // phi of the machined lift
  double cam_torque_N_m;            // T_c
  double contact_stiffness_N_per_m; // K_h
  double friction_force_N;          // F_cb, signed (positive opposes upward motion)
  double lift_m;                    // machined lift s(theta_c)
  double ideal_lift_m;              // ideal program lift at theta_c
  // The designer's numbers (docs/model.md sections 11.3, 12.2, 12.3):
  double theoretical_velocity_m_per_s;  // s'_ideal(theta_c) w
  double theoretical_jerk_m_per_s3;     // s'''_ideal(theta_c) w^3
  double contact_stress_Pa;             // Hertz p_max under F_c (contact.h)
  double spring_force_N;                // S = F_p + the spring's force on the follower
  double spring_required_force_N;       // Q = -(inertia + F_w): the S at which F_v = 0
  // S / Q, the spring margin; empty where Q <= 0 (the follower's inertia
  // and load press it onto the cam: nothing for the spring to hold).
  std::optional<double> spring_margin() const {
    if (spring_required_force_N > 0.0) return spring_force_N / spring_required_force_N;
    return std::nullopt;
  }
};

// What the equations found besides dx/dt, for a sample: the forces and
// the inertia terms of the spring margin's Q.
struct SampleForces {
  double vertical_N;               // F_v
  double friction_N;               // F_cb, signed
  double torque_N_m;               // T_c
  double follower_accel_m_per_s2;  // the valve-side mass's acceleration
  double spring_N;                 // the spring's force on the follower less F_p
  double roller_inertia_N;         // M_r y2'' (0 where the roller is not a mass of its own)
  double follower_inertia_N;       // M_f y3''
};

// The sample of a model at time t and cam angle theta (cam speed
// cam_speed) from the contact there and the forces: the same fields for
// every model (the full one and the reduced ones, reduced_follower_system.h).
// `derived` gives F_p and the contact; `program` the ideal program, whose
// values are the contact's lift's when ideal_lift.
SystemSample make_system_sample(const DerivedProperties& derived, const CamProgram& program, bool ideal_lift,
                                double t, double theta, double cam_speed, const ContactState& contact,
                                const SampleForces& forces, double work_load_N);

class CamFollowerSystem {
 public:
  // `lift` is the machined lift that drives the dynamics; null means the
  // ideal program. The ideal program always defines the segments and the
  // theoretical acceleration of the criteria.
  //
  // `program` is the ideal program built from params.program (the engine
  // builds it once per case, engine/setup.h, every table fitted once); the
  // model never reads params.program itself. The first form builds it here
  // (tests, examples and benchmarks without tables).
  explicit CamFollowerSystem(const CamFollowerParameters& params,
                             std::shared_ptr<const LiftProfile> lift = nullptr);
  CamFollowerSystem(const CamFollowerParameters& params, std::shared_ptr<const CamProgram> program,
                    std::shared_ptr<const LiftProfile> lift);

  std::size_t size() const { return 2 * dof_; }
  std::size_t degrees_of_freedom() const { return dof_; }
  static constexpr std::size_t kStateSizes[] = {14, 8};  // size() with and without surge (solvers/ode_system.h)
  bool surge() const { return dof_ == 7; }

  // dx/dt at time t [s] (system interface of solvers/).
  void rhs(double t, std::span<const double> x, std::span<double> dxdt) const;

  // Static equilibrium with the steady shaft twist theta_c = -C_b w / K_sf
  // and theta_c' = w, at t = 0 (docs/model.md section 8), under the work load at that
  // cam angle: F_w pushes the follower onto the cam and the chain
  // (follower, contact, camshaft in series, K_eq) shares it with the return
  // spring, so the contact carries dF = F_w K_eq / (K_eq + K_rs) more and
  // y3 = -dF / K_eq (the spring's masses in its static shape).
  std::vector<double> initial_state() const;

  SystemSample sample(double t, std::span<const double> x) const;

  // Event functions (docs/model.md section 11.2), for solvers that locate them:
  //   g0 = K_h cos^2(phi) (s + y1 - y2) + F_p, the unclamped vertical contact
  //        force: falling through zero is lift-off, rising is re-contact
  //        (F_v = max(0, g0) switches there);
  //   g1 = y3' (|y3'| - v_stick) mu_g |tan phi|: zero at y3' = 0 and at
  //        the edges of the stick band, where there is friction (with
  //        mu_g = 0, or on a perfect dwell where phi = 0, g1 = 0: no event). The friction switches where
  //        the follower enters the band; a reversal at speed crosses all three
  //        zeros within one step, an odd number of sign changes, so it is
  //        located as one event.
  //   g2 = sin(pi m(theta_c)), m rising by one between consecutive
  //        acceleration steps of the lift (parabolic and simple harmonic
  //        dwell transitions, parabolic mid-segment) and steps of the work
  //        load (a segment's own F_w, the rows of a work-load table): a zero
  //        at each, so the adaptive solvers restart across them (present
  //        only if there are such steps).
  static constexpr std::size_t kContactEvent = 0;
  static constexpr std::size_t kFrictionEvent = 1;
  static constexpr std::size_t kLiftDiscontinuityEvent = 2;
  std::size_t count() const { return breaks_.empty() ? 2 : 3; }
  void values(double t, std::span<const double> x, std::span<double> g) const;
  // rhs(t, x, dxdt) and values(t, x, g) in one evaluation of the contact
  // (the integrators' FSAL point), with exactly their results.
  void rhs_and_values(double t, std::span<const double> x, std::span<double> dxdt,
                      std::span<double> g) const;

  // The right-hand side split by what it reads (solvers/ode_system.h,
  // SecondOrderSplitSystem): the contact, which costs nearly all of it (the
  // lift, its pressure angle and curvature, K_h, the unclamped force), depends
  // on the positions q = x[0..n) alone; the accelerations then add the
  // velocities. rhs(t, x, dxdt) is dq/dt = v and
  // dv/dt = accelerations(t, q, v, position_terms(t, q)), to the bit.
  // The contact (reference/follower_forces.h) at the positions.
  using ContactState = coscad::ContactState;
  using PositionTerms = ContactState;
  PositionTerms position_terms(double t, const double* q) const;
  // dv/dt into a[0..n).
  void accelerations(double t, const double* q, const double* v, const PositionTerms& contact,
                     double* a) const;
  // values(t, x, g) from the contact at x's positions.
  void values_with(double t, std::span<const double> x, const PositionTerms& contact,
                   std::span<double> g) const;

  // The guide friction's stick band (docs/model.md section 7.2, R36;
  // reference/follower_forces.h).
  static constexpr double kStickVelocity_m_per_s = coscad::kStickVelocity_m_per_s;
  static constexpr double kStickRelaxation_s = coscad::kStickRelaxation_s;

  // Where the right-hand side switches branch: the contact closed or open,
  // and the guide friction at +F_max, -F_max (sliding, or breaking away in
  // the band) or holding (0). rhs_in_mode evaluates the equations with the
  // branches of `mode` whatever the state, so a difference quotient about a
  // state of that mode never crosses a switch (the Jacobian CVODE uses).
  // rhs_in_mode(t, x, mode_at(t, x), dxdt) is rhs(t, x, dxdt) to the bit.
  struct Mode {
    bool contact;
    int friction;  // +1: F_cb = +F_max, -1: -F_max, 0: the holding force
  };
  Mode mode_at(double t, std::span<const double> x) const;
  void rhs_in_mode(double t, std::span<const double> x, const Mode& mode, std::span<double> dxdt) const;

  // F_w at cam angle theta [N], positive opposing the lift (docs/model.md section 7.3).
  double work_load_N(double theta_rad) const {
    return constant_load_ ? params_.follower.work_load_N : variable_work_load_N(theta_rad);
  }

  const CamFollowerParameters& parameters() const { return params_; }
  const DerivedProperties& derived() const { return derived_; }
  const CamProgram& program() const { return *program_; }
  const LiftProfile& lift() const { return *lift_; }
  // The lift values at cam angle theta: the machined lift's.
  LiftValues lift_at(double theta) const {
    return ideal_lift_ ? program_->at(theta) : lift_->at(theta);
  }
  bool ideal_lift() const { return ideal_lift_; }
  // K_h(R_c) of derived().contact.
  const ContactStiffness& contact_stiffness() const { return stiffness_; }
  // The cam angles [rad], sorted, where the lift's acceleration or the work
  // load steps (the restart event g2).
  const std::vector<double>& breaks() const { return breaks_; }

 private:
  // What the equations found besides dx/dt (for the samples).
  struct Forces {
    double vertical_N;               // F_v
    double friction_N;               // F_cb, signed
    double torque_N_m;               // T_c
    double follower_accel_m_per_s2;  // y3''
    double spring_N;                 // F_spring, the spring's force on the follower less F_p
  };
  // The equations at (t, x): dx/dt into dxdt, the contact they used into
  // `contact` and the forces into `forces`.
  void evaluate(double t, std::span<const double> x, std::span<double> dxdt,
                ContactState& contact, Forces& forces) const;
  // The accelerations at (t, q, v) with the contact at q, into a[0..n), and
  // the forces into `forces`.
  // With `frozen`, the branches of that mode instead of the state's; the
  // mode found into `found` if not null.
  void accelerate(double t, const double* q, const double* v, const ContactState& contact,
                  double* a, Forces& forces, const Mode* frozen = nullptr, Mode* found = nullptr) const;
  // The contact at positions q (cam angle theta = q[0], shaft y1 = q[1],
  // roller y2 = q[2]).
  ContactState contact_at(const double* q) const;
  // g of values() from the contact at x.
  void event_values(const ContactState& c, std::span<const double> x, std::span<double> g) const;

  double variable_work_load_N(double theta_rad) const;

  CamFollowerParameters params_;
  bool constant_load_ = true;            // F_w = follower.work_load_N everywhere
  std::vector<double> segment_load_N_;   // F_w's constant on each segment
  std::shared_ptr<const CamProgram> program_;
  std::shared_ptr<const LiftProfile> lift_;
  bool ideal_lift_;             // lift_ is program_: call it without the virtual dispatch
  std::vector<double> breaks_;  // acceleration steps of the lift and steps of the work load [rad]
  void add_work_load_breaks();
  DerivedProperties derived_;
  ContactStiffness stiffness_;  // K_h(R_c) of derived_.contact
  // 1 / the masses and the inertia of the equations: the accelerations are
  // products (a division would add its latency to every stage).
  struct InverseMasses {
    double inertia;     // 1 / I_c
    double camshaft;    // 1 / M_c
    double roller;      // 1 / M_r
    double follower;    // 1 / M_f
    double chain[3];    // 1 / M1, M2, M3
  } inverse_{};
  std::size_t dof_;
};

}  // namespace coscad
