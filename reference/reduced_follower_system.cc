#include "reference/reduced_follower_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coscad {

ReducedFollowerSystem::ReducedFollowerSystem(std::shared_ptr<const CamFollowerSystem> full, ModelKind kind)
    : full_(std::move(full)), kind_(kind) {
  if (kind_ == ModelKind::seven_dof) throw std::logic_error("ReducedFollowerSystem: seven_dof is the full model");
  if (full_->surge()) throw std::logic_error("ReducedFollowerSystem: the full model must be built without surge");
  const CamFollowerParameters& p = full_->parameters();
  dof_ = kind_ == ModelKind::one_mass ? 1 : 2;
  derived_ = full_->derived();
  constexpr double rigid = std::numeric_limits<double>::infinity();
  // F_p of (4.7) with the rigid links' compliances zero: the contact alone
  // (one_mass) or the contact and K_f (two_mass) in series with K_rs.
  const double k_f = kind_ == ModelKind::one_mass ? rigid : p.follower.stiffness_N_per_m;
  derived_.preload_N = preload(k_f, derived_.contact_stiffness_base_N_per_m, rigid, p.spring.stiffness_N_per_m,
                               p.spring.initial_compression_m);
  const double m_f = full_->derived().follower_mass_kg;  // M_f plus the lumped share
  if (kind_ == ModelKind::one_mass) {
    m_cam_ = m_valve_ = p.follower.roller_mass_kg + m_f;
    derived_.follower_mass_kg = m_valve_;
    derived_.follower_damping_N_s_per_m = 0.0;
  } else {
    m_cam_ = p.follower.roller_mass_kg;
    m_valve_ = m_f;
  }
  inverse_cam_ = 1.0 / m_cam_;
  inverse_valve_ = 1.0 / m_valve_;
  k_f_ = p.follower.stiffness_N_per_m;
  c_f_ = derived_.follower_damping_N_s_per_m;
  k_rs_ = p.spring.stiffness_N_per_m;
  c_rs_ = derived_.chain.total_damping_N_s_per_m;
}

ContactState ReducedFollowerSystem::contact_at(double t, const double* q) const {
  // The rigid cam: y1 = 0, theta_c = w t; the roller is q[0].
  return contact_state(derived_.geometry, full_->contact_stiffness(), full_->lift_at(cam_angle(t)), 0.0, q[0],
                       derived_.preload_N);
}

std::vector<double> ReducedFollowerSystem::initial_state() const {
  std::vector<double> x(size(), 0.0);
  const double w = derived_.omega_rad_per_s;
  const double load = work_load_N(0.0);
  const LiftValues start = program().at(0.0);
  const double s0 = start.s, v0 = start.ds * w;
  if (load != 0.0 || s0 != 0.0 || v0 != 0.0) {
    const double zero[2] = {0.0, 0.0};
    const ContactState c = contact_at(0.0, zero);
    const double k_contact = c.y_sq / (c.r2 * c.compliance_m_per_N);  // K_h cos^2(phi)
    constexpr double rigid = std::numeric_limits<double>::infinity();
    const double k_f = kind_ == ModelKind::one_mass ? rigid : k_f_;
    const StaticPositions y = static_follower_positions(rigid, k_contact, k_f, k_rs_, load, s0);
    x[0] = y.y2;
    if (dof_ == 2) x[1] = y.y3;
    for (std::size_t i = 0; i < dof_; ++i) x[dof_ + i] = v0;
  }
  return x;
}

void ReducedFollowerSystem::accelerate(double t, const double* q, const double* v, const ContactState& c,
                                       double* a, Forces& out, const Mode* frozen, Mode* found) const {
  const double theta = cam_angle(t);
  const double g0 = c.unclamped_force_N;
  const double fv = frozen ? (frozen->contact ? g0 : 0.0) : std::max(0.0, g0);
  const double fp = derived_.preload_N;
  // The valve-side mass: the one body, or the follower joined to the roller.
  const std::size_t valve = dof_ - 1;
  const double y = q[valve], vy = v[valve];
  const double spring = k_rs_ * y + c_rs_ * vy;
  double free;
  if (dof_ == 1) {
    free = fv - fp - spring - work_load_N(theta);
  } else {
    const double link = c_f_ * (v[0] - v[1]) + k_f_ * (q[0] - q[1]);
    a[0] = (-link + fv - fp) * inverse_cam_;
    free = link - spring - work_load_N(theta);
  }
  const double friction_max = derived_.friction_factor * fv * std::abs(c.tan_phi);
  const GuideFriction gf = guide_friction(free, friction_max, vy, m_valve_, frozen ? &frozen->friction : nullptr);
  if (found) *found = Mode{g0 > 0.0, gf.mode};
  a[valve] = (free - gf.force_N) * inverse_valve_;
  out.vertical_N = fv;
  out.friction_N = gf.force_N;
  out.torque_N_m = fv * c.lift.ds;
  out.spring_N = spring;
}

void ReducedFollowerSystem::rhs(double t, std::span<const double> x, std::span<double> dx) const {
  const ContactState c = contact_at(t, x.data());
  for (std::size_t i = 0; i < dof_; ++i) dx[i] = x[dof_ + i];
  Forces f;
  accelerate(t, x.data(), x.data() + dof_, c, dx.data() + dof_, f, nullptr, nullptr);
}

void ReducedFollowerSystem::event_values(double t, const ContactState& c, std::span<const double> x,
                                         std::span<double> g) const {
  g[kContactEvent] = c.unclamped_force_N;
  g[kFrictionEvent] = friction_event_value(x[2 * dof_ - 1], derived_.friction_factor, c.tan_phi);
  const std::vector<double>& breaks = full_->breaks();
  if (!breaks.empty()) g[kLiftDiscontinuityEvent] = break_event_value(breaks, cam_angle(t));
}

void ReducedFollowerSystem::values(double t, std::span<const double> x, std::span<double> g) const {
  event_values(t, contact_at(t, x.data()), x, g);
}

void ReducedFollowerSystem::rhs_and_values(double t, std::span<const double> x, std::span<double> dx,
                                           std::span<double> g) const {
  const ContactState c = contact_at(t, x.data());
  for (std::size_t i = 0; i < dof_; ++i) dx[i] = x[dof_ + i];
  Forces f;
  accelerate(t, x.data(), x.data() + dof_, c, dx.data() + dof_, f, nullptr, nullptr);
  event_values(t, c, x, g);
}

ReducedFollowerSystem::Mode ReducedFollowerSystem::mode_at(double t, std::span<const double> x) const {
  const ContactState c = contact_at(t, x.data());
  double a[2];
  Forces f;
  Mode m{};
  accelerate(t, x.data(), x.data() + dof_, c, a, f, nullptr, &m);
  return m;
}

void ReducedFollowerSystem::rhs_in_mode(double t, std::span<const double> x, const Mode& mode,
                                        std::span<double> dx) const {
  const ContactState c = contact_at(t, x.data());
  for (std::size_t i = 0; i < dof_; ++i) dx[i] = x[dof_ + i];
  Forces f;
  accelerate(t, x.data(), x.data() + dof_, c, dx.data() + dof_, f, &mode, nullptr);
}

SystemSample ReducedFollowerSystem::sample(double t, std::span<const double> x) const {
  const ContactState c = contact_at(t, x.data());
  double a[2];
  Forces f;
  accelerate(t, x.data(), x.data() + dof_, c, a, f, nullptr, nullptr);
  const double theta = cam_angle(t);
  const double a_valve = a[dof_ - 1];
  // Q = -(M_r y2'' + M_f y3'' + F_w): the one body's m y'' for one_mass.
  const SampleForces sf{f.vertical_N,
                        f.friction_N,
                        f.torque_N_m,
                        a_valve,
                        f.spring_N,
                        dof_ == 2 ? m_cam_ * a[0] : 0.0,
                        m_valve_ * a_valve};
  return make_system_sample(derived_, program(), full_->ideal_lift(), t, theta, derived_.omega_rad_per_s, c, sf,
                            work_load_N(theta));
}

void ReducedFollowerSystem::full_state(double t, std::span<const double> x, std::span<double> out) const {
  const std::size_t n = dof_;
  out[0] = cam_angle(t);
  out[1] = 0.0;
  out[2] = x[0];
  out[3] = x[n - 1];
  out[4] = derived_.omega_rad_per_s;
  out[5] = 0.0;
  out[6] = x[n];
  out[7] = x[2 * n - 1];
}

double ReducedFollowerSystem::closing_velocity(double t, std::span<const double> x) const {
  return full_->lift_at(cam_angle(t)).ds * derived_.omega_rad_per_s - x[dof_];
}

}  // namespace coscad
