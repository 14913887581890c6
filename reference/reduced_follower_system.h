// The reduced cam-follower models (docs/model.md section 18): a rigid cam
// turning at the constant drive speed (theta_c = w t exactly), a massless
// return spring (as spring.surge = false), and the full model's unilateral
// Hertz line contact, guide friction and work load, on
//   one_mass: one body m = M_r + M_f (+ the lumped spring share), state (y, y'):
//     m y'' = F_v - F_p - K_rs y - C_rs y' - F_w - F_cb
//   two_mass: the roller m1 = M_r (the contact acts on it) and the follower
//     m2 = M_f (+ the lumped share) joined by K_f and C_f (4.13), state
//     (y2, y3, y2', y3'):
//     m1 y2'' = -C_f (y2' - y3') - K_f (y2 - y3) + F_v - F_p
//     m2 y3'' =  C_f (y2' - y3') + K_f (y2 - y3) - K_rs y3 - C_rs y3' - F_w - F_cb
// with F_v = max(0, K_h(theta) cos^2(phi) (s(theta) - y_roller) + F_p), the
// preload F_p of (4.7) with the rigid links' stiffnesses infinite. They are
// the limits of the full model (reference/cam_follower_system.h) with
// K_sf, K_vs -> infinity (and K_f for one_mass), surge off.
//
// The model wraps the full model built from the same parameters (with
// spring.surge = false): the program, the machined lift, K_h, the work load,
// the restart breaks and the derived properties are the full model's, and
// the contact, friction, events and samples are the shared functions of
// reference/follower_forces.h and make_system_sample.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "reference/cam_follower_system.h"
#include "reference/model_kind.h"

namespace coscad {

class ReducedFollowerSystem {
 public:
  // `full` is the full model of the same parameters without surge; `kind`
  // one_mass or two_mass.
  ReducedFollowerSystem(std::shared_ptr<const CamFollowerSystem> full, ModelKind kind);

  ModelKind kind() const { return kind_; }
  std::size_t size() const { return 2 * dof_; }
  std::size_t degrees_of_freedom() const { return dof_; }
  static constexpr std::size_t kStateSizes[] = {2, 4};  // one_mass, two_mass

  void rhs(double t, std::span<const double> x, std::span<double> dxdt) const;

  // Static equilibrium at t = 0 on the program's own lift and velocity
  // there, under the work load (as the full model's, docs/model.md section 8).
  std::vector<double> initial_state() const;

  SystemSample sample(double t, std::span<const double> x) const;

  // The full model's event functions (docs/model.md section 11.2): g0 the
  // unclamped contact force, g1 the friction event of the valve-side mass,
  // g2 the restart at the lift's and the work load's steps.
  static constexpr std::size_t kContactEvent = CamFollowerSystem::kContactEvent;
  static constexpr std::size_t kFrictionEvent = CamFollowerSystem::kFrictionEvent;
  static constexpr std::size_t kLiftDiscontinuityEvent = CamFollowerSystem::kLiftDiscontinuityEvent;
  std::size_t count() const { return full_->breaks().empty() ? 2 : 3; }
  void values(double t, std::span<const double> x, std::span<double> g) const;
  void rhs_and_values(double t, std::span<const double> x, std::span<double> dxdt, std::span<double> g) const;

  // The branches of the right-hand side (CamFollowerSystem::Mode), for
  // CVODE's Jacobian: rhs_in_mode(t, x, mode_at(t, x), dx) is rhs(t, x, dx).
  using Mode = CamFollowerSystem::Mode;
  Mode mode_at(double t, std::span<const double> x) const;
  void rhs_in_mode(double t, std::span<const double> x, const Mode& mode, std::span<double> dxdt) const;

  // The state in the full model's order without surge, (theta_c, y1, y2,
  // y3, theta_c', y1', y2', y3') with theta_c = w t, y1 = 0 and, for
  // one_mass, y2 = y3 = y: what the results record (the same CSV columns
  // and flights as the full model). out has 8 values.
  void full_state(double t, std::span<const double> x, std::span<double> out) const;
  static constexpr std::size_t kFullStateSize = 8;
  // The cam angle theta_c = w t [rad].
  double cam_angle(double t) const { return derived_.omega_rad_per_s * t; }
  // The closing velocity d(s - y_roller)/dt = s'(theta) w - y_roller'.
  double closing_velocity(double t, std::span<const double> x) const;

  double work_load_N(double theta_rad) const { return full_->work_load_N(theta_rad); }
  // The full model's, with F_p of the rigid links and, for one_mass,
  // follower_mass_kg the one body's mass m.
  const DerivedProperties& derived() const { return derived_; }
  const CamFollowerParameters& parameters() const { return full_->parameters(); }
  const CamProgram& program() const { return full_->program(); }
  const LiftProfile& lift() const { return full_->lift(); }
  const CamFollowerSystem& full() const { return *full_; }
  // The cam-side mass the contact acts on (m for one_mass, M_r for two_mass)
  // and the valve-side mass (m, or M_f plus the lumped share).
  double cam_side_mass_kg() const { return m_cam_; }
  double valve_side_mass_kg() const { return m_valve_; }

 private:
  struct Forces {
    double vertical_N, friction_N, torque_N_m, spring_N;
  };
  ContactState contact_at(double t, const double* q) const;
  void accelerate(double t, const double* q, const double* v, const ContactState& c, double* a, Forces& f,
                  const Mode* frozen, Mode* found) const;
  void event_values(double t, const ContactState& c, std::span<const double> x, std::span<double> g) const;

  std::shared_ptr<const CamFollowerSystem> full_;
  ModelKind kind_;
  std::size_t dof_;
  DerivedProperties derived_;
  double m_cam_, m_valve_;
  double inverse_cam_, inverse_valve_;
  double k_f_, c_f_, k_rs_, c_rs_;
};

}  // namespace coscad
