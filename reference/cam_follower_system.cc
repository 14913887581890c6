#include "reference/cam_follower_system.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace coscad {

CamFollowerSystem::CamFollowerSystem(const CamFollowerParameters& p,
                                     std::shared_ptr<const LiftProfile> lift)
    : CamFollowerSystem(p, std::make_shared<const CamProgram>(p.program), std::move(lift)) {}

CamFollowerSystem::CamFollowerSystem(const CamFollowerParameters& p, std::shared_ptr<const CamProgram> program,
                                     std::shared_ptr<const LiftProfile> lift)
    : params_(p), program_(std::move(program)), dof_(p.spring.surge ? 7 : 4) {
  lift_ = lift ? std::move(lift) : program_;
  ideal_lift_ = lift_ == program_;
  breaks_ = lift_->acceleration_discontinuities();
  std::sort(breaks_.begin(), breaks_.end());
  DerivedProperties& d = derived_;
  d.omega_rad_per_s = p.speed_rpm * 2.0 * std::numbers::pi / 60.0;
  d.geometry = make_cam_geometry(p.cam);
  d.contact = {d.geometry.roller_radius_m, p.cam.thickness_m, p.cam.contact_eta_m2_per_N,
               p.cam.contact_radius_cap_m};
  stiffness_ = ContactStiffness(d.contact);
  d.contact_stiffness_base_N_per_m = stiffness_(d.geometry.base_radius_m);
  d.preload_N = preload(p.follower.stiffness_N_per_m, d.contact_stiffness_base_N_per_m,
                        p.camshaft.transverse_stiffness_N_per_m, p.spring.stiffness_N_per_m,
                        p.spring.initial_compression_m);
  d.cam = cam_mass_properties(p.cam, *program_);
  d.total_mass_kg = d.cam.mass_kg + p.camshaft.mass_kg;
  d.total_inertia_kg_m2 = d.cam.inertia_kg_m2 + p.camshaft.inertia_kg_m2;
  d.follower_damping_N_s_per_m =
      p.follower.damping_ratio * 2.0 * std::sqrt(p.follower.stiffness_N_per_m * p.follower.mass_kg);
  d.follower_mass_kg = p.follower.mass_kg + (p.spring.surge ? 0.0 : p.spring.mass_kg * p.spring.irs0_lumped_mass_fraction);
  d.friction_factor = p.follower.friction_coefficient *
                      (2.0 * p.follower.guide_a_m + p.follower.guide_b_m) / p.follower.guide_b_m;
  d.chain = make_spring_chain(p.spring);
  inverse_.inertia = 1.0 / d.total_inertia_kg_m2;
  inverse_.camshaft = 1.0 / d.total_mass_kg;
  inverse_.roller = 1.0 / p.follower.roller_mass_kg;
  inverse_.follower = 1.0 / d.follower_mass_kg;
  for (std::size_t i = 0; i < 3; ++i) inverse_.chain[i] = 1.0 / d.chain.mass_kg[i];
  // The program's own segments (given, or found in a whole-cam table,
  // which carry no load of their own).
  const std::vector<SegmentSpec>& specs = program_->segment_specs();
  for (const SegmentSpec& s : specs) {
    if (s.work_load_N) constant_load_ = false;
  }
  if (!p.follower.work_load_table_deg.empty()) constant_load_ = false;
  for (std::size_t i = 0; i < program_->segments().size(); ++i) {
    segment_load_N_.push_back(i < specs.size() && specs[i].work_load_N ? *specs[i].work_load_N
                                                                       : p.follower.work_load_N);
  }
  add_work_load_breaks();
}

void CamFollowerSystem::add_work_load_breaks() {
  // Steps of the work load are discontinuities of the right-hand side as the
  // lift's acceleration steps are (docs/model.md section 7.3), so the same
  // event restarts the adaptive solvers across them: a per-segment load
  // steps where a segment's load differs from the one before it, and a
  // work-load table, linear between its rows, has a kink at each row.
  const std::vector<Segment>& segs = program_->segments();
  const std::size_t n = segs.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (segment_load_N_[i] != segment_load_N_[(i + n - 1) % n]) breaks_.push_back(wrap_angle(segs[i].start_rad));
  }
  for (double deg : params_.follower.work_load_table_deg) breaks_.push_back(deg * std::numbers::pi / 180.0);
  std::sort(breaks_.begin(), breaks_.end());
  // One break where a lift step and a load step coincide (the same segment
  // end computed twice).
  constexpr double kSameBreakRad = 1e-12;
  breaks_.erase(std::unique(breaks_.begin(), breaks_.end(),
                            [](double a, double b) { return b - a <= kSameBreakRad; }),
                breaks_.end());
}

double CamFollowerSystem::variable_work_load_N(double theta) const {
  double load = segment_load_N_[program_->segment_index(theta)];
  const std::vector<double>& deg = params_.follower.work_load_table_deg;
  if (deg.empty()) return load;
  const std::vector<double>& f = params_.follower.work_load_table_N;
  const double w = wrap_angle(theta) * 180.0 / std::numbers::pi;
  // Periodic: the interval [last, first + 360) wraps.
  const std::size_t n = deg.size();
  const std::size_t hi = static_cast<std::size_t>(std::upper_bound(deg.begin(), deg.end(), w) - deg.begin());
  const std::size_t a = hi == 0 ? n - 1 : hi - 1, b = hi == n ? 0 : hi;
  double x0 = deg[a], x1 = deg[b];
  double x = w;
  if (x1 <= x0) {  // across the wrap
    x1 += 360.0;
    if (x < x0) x += 360.0;
  }
  const double u = (x - x0) / (x1 - x0);
  return load + f[a] + u * (f[b] - f[a]);
}

std::vector<double> CamFollowerSystem::initial_state() const {
  std::vector<double> x(size(), 0.0);
  const double w = derived_.omega_rad_per_s;
  x[0] = -params_.camshaft.bearing_damping_N_m_s_per_rad * w /
         params_.camshaft.torsional_stiffness_N_m_per_rad;
  x[dof_] = w;
  const double load = work_load_N(x[0]);
  // The follower starts on the program's own state at theta_c(0): its lift
  // s0 and velocity s0' omega (0 on a dwell at 0 deg; a table's fitted curve
  // may be off 0 there), so that no false impact starts the run
  // (docs/model.md section 8).
  const LiftValues start = program_->at(x[0]);
  const double s0 = start.s, v0 = start.ds * w;
  if (load != 0.0 || s0 != 0.0 || v0 != 0.0) {
    const ContactState c = contact_at(x.data());
    const double k_contact = c.y_sq / (c.r2 * c.compliance_m_per_N);  // K_h cos^2(phi)
    const StaticPositions y =
        static_follower_positions(params_.camshaft.transverse_stiffness_N_per_m, k_contact,
                                  params_.follower.stiffness_N_per_m, params_.spring.stiffness_N_per_m, load, s0);
    x[1] = y.y1;
    x[2] = y.y2;
    x[3] = y.y3;
    x[dof_ + 2] = v0;
    x[dof_ + 3] = v0;
    if (dof_ == 7) {
      const std::array<double, 3> r = spring_chain_static_shape(derived_.chain);  // M1, M2, M3
      x[4] = r[2] * x[3];
      x[5] = r[1] * x[3];
      x[6] = r[0] * x[3];
      x[dof_ + 4] = r[2] * v0;
      x[dof_ + 5] = r[1] * v0;
      x[dof_ + 6] = r[0] * v0;
    }
  }
  return x;
}

void CamFollowerSystem::rhs(double t, std::span<const double> x, std::span<double> dxdt) const {
  ContactState contact;
  Forces forces;
  evaluate(t, x, dxdt, contact, forces);
}

void CamFollowerSystem::rhs_and_values(double t, std::span<const double> x, std::span<double> dxdt,
                                       std::span<double> g) const {
  ContactState contact;
  Forces forces;
  evaluate(t, x, dxdt, contact, forces);
  event_values(contact, x, g);
}

SystemSample CamFollowerSystem::sample(double t, std::span<const double> x) const {
  double dx[14];
  ContactState contact;
  Forces f;
  evaluate(t, x, std::span<double>(dx, size()), contact, f);
  const double theta = x[0];
  const SampleForces sf{f.vertical_N,
                        f.friction_N,
                        f.torque_N_m,
                        f.follower_accel_m_per_s2,
                        f.spring_N,
                        params_.follower.roller_mass_kg * dx[dof_ + 2],
                        derived_.follower_mass_kg * dx[dof_ + 3]};
  return make_system_sample(derived_, *program_, ideal_lift_, t, theta, x[dof_], contact, sf, work_load_N(theta));
}

SystemSample make_system_sample(const DerivedProperties& d, const CamProgram& program, bool ideal_lift, double t,
                                double theta, double cam_speed, const ContactState& contact, const SampleForces& f,
                                double work_load_N) {
  const double w = d.omega_rad_per_s;
  // The ideal program's values at theta: the machined lift's own when there
  // is no lift error.
  const LiftValues ideal = ideal_lift ? contact.lift : program.at(theta);
  SystemSample s{};
  s.time_s = t;
  s.cam_angle_rad = theta;
  s.cam_speed_rad_per_s = cam_speed;
  s.segment = program.segment_index(theta);
  s.theoretical_accel_m_per_s2 = ideal.d2s * w * w;
  s.lift_m = contact.lift.s;
  s.ideal_lift_m = ideal.s;
  s.follower_accel_m_per_s2 = f.follower_accel_m_per_s2;
  s.vertical_force_N = f.vertical_N;
  s.contact_force_N = f.vertical_N / std::sqrt(contact.cos2_phi());  // F_c = F_v / cos(phi) (4.5)
  s.pressure_angle_rad = std::atan(contact.tan_phi);
  s.cam_torque_N_m = f.torque_N_m;
  s.contact_stiffness_N_per_m = contact.stiffness_N_per_m();
  s.friction_force_N = f.friction_N;
  s.theoretical_velocity_m_per_s = ideal.ds * w;
  s.theoretical_jerk_m_per_s3 = ideal.d3s * (w * w * w);
  s.contact_stress_Pa =
      hertz_contact_stress_Pa(d.contact, s.contact_force_N, profile_curvature_radius(d.geometry, contact.lift));
  // The spring margin's forces (docs/model.md section 12.3): S, the spring's
  // whole force on the follower, and Q, the force the follower needs to
  // follow the cam, -(M_r y2'' + M_f y3'' + F_w). The equations give
  // S - Q = F_v - F_cb.
  s.spring_force_N = d.preload_N + f.spring_N;
  s.spring_required_force_N = -(f.roller_inertia_N + f.follower_inertia_N + work_load_N);
  return s;
}

CamFollowerSystem::ContactState CamFollowerSystem::contact_at(const double* q) const {
  return contact_state(derived_.geometry, stiffness_, lift_at(q[0]), q[1], q[2], derived_.preload_N);
}

void CamFollowerSystem::values(double, std::span<const double> x, std::span<double> g) const {
  event_values(contact_at(x.data()), x, g);
}

void CamFollowerSystem::event_values(const ContactState& c, std::span<const double> x,
                                     std::span<double> g) const {
  g[kContactEvent] = c.unclamped_force_N;
  // The friction switches from Coulomb to the holding force where the
  // follower enters the stick band |y3'| <= v_stick: g1 changes sign at both
  // edges and at y3' = 0, weighted by mu_g |tan phi| (F_max per unit F_v)
  // so that there is no event where there is no friction (mu_g = 0, or
  // phi = 0 on a perfect dwell, where y3' only rings about zero). Inside the band the right-hand side is continuous
  // and a held follower's velocity decays to zero without a sign change
  // (the relaxation of accelerate()), so a follower at rest, or hovering at
  // rounding level, gives no events.
  g[kFrictionEvent] = friction_event_value(x[dof_ + 3], derived_.friction_factor, c.tan_phi);
  if (!breaks_.empty()) g[kLiftDiscontinuityEvent] = break_event_value(breaks_, x[0]);
}

void CamFollowerSystem::evaluate(double t, std::span<const double> x, std::span<double> dx,
                                 ContactState& contact, Forces& out) const {
  const std::size_t n = dof_;
  const double* q = x.data();
  const double* v = x.data() + n;
  // Contact (4.4, 4.8-4.11).
  contact = contact_at(q);
  for (std::size_t i = 0; i < n; ++i) dx[i] = v[i];
  accelerate(t, q, v, contact, dx.data() + n, out);
}

CamFollowerSystem::PositionTerms CamFollowerSystem::position_terms(double, const double* q) const {
  return contact_at(q);
}

void CamFollowerSystem::accelerations(double t, const double* q, const double* v,
                                      const PositionTerms& contact, double* a) const {
  Forces unused;
  accelerate(t, q, v, contact, a, unused);
}

void CamFollowerSystem::values_with(double, std::span<const double> x, const PositionTerms& contact,
                                    std::span<double> g) const {
  event_values(contact, x, g);
}

CamFollowerSystem::Mode CamFollowerSystem::mode_at(double t, std::span<const double> x) const {
  const ContactState contact = contact_at(x.data());
  double a[7];
  Forces unused;
  Mode m{};
  accelerate(t, x.data(), x.data() + dof_, contact, a, unused, nullptr, &m);
  return m;
}

void CamFollowerSystem::rhs_in_mode(double t, std::span<const double> x, const Mode& mode,
                                    std::span<double> dx) const {
  const std::size_t n = dof_;
  const ContactState contact = contact_at(x.data());
  for (std::size_t i = 0; i < n; ++i) dx[i] = x[n + i];
  Forces unused;
  accelerate(t, x.data(), x.data() + n, contact, dx.data() + n, unused, &mode, nullptr);
}

void CamFollowerSystem::accelerate(double t, const double* q, const double* v,
                                   const ContactState& contact, double* acc, Forces& out,
                                   const Mode* frozen, Mode* found) const {
  const DerivedProperties& d = derived_;
  const CamshaftParameters& cs = params_.camshaft;
  const FollowerParameters& fp = params_.follower;
  const std::size_t n = dof_;

  const double theta = q[0], y1 = q[1], y2 = q[2], y3 = q[3];
  const double w_c = v[0], v1 = v[1], v2 = v[2], v3 = v[3];

  // The clamp of the contact force that models jump.
  const LiftValues& lift = contact.lift;
  const double tan_phi = contact.tan_phi;
  const double fp_static = d.preload_N;
  const double g0 = contact.unclamped_force_N;
  const double fv = frozen ? (frozen->contact ? g0 : 0.0) : std::max(0.0, g0);

  const double torque = fv * lift.ds;
  const double w = d.omega_rad_per_s;

  // Torsional drive (reconstructed 4.4.1).
  const double theta_acc = (cs.torsional_stiffness_N_m_per_rad * (w * t - theta) +
                            cs.torsional_damping_N_m_s_per_rad * (w - w_c) -
                            cs.bearing_damping_N_m_s_per_rad * w_c - torque) *
                           inverse_.inertia;
  // Translational system (4.12).
  const double y1_acc = (-cs.transverse_damping_N_s_per_m * v1 -
                         cs.transverse_stiffness_N_per_m * y1 - fv + fp_static) *
                        inverse_.camshaft;
  const double follower_link = d.follower_damping_N_s_per_m * (v2 - v3) + fp.stiffness_N_per_m * (y2 - y3);
  const double y2_acc = (-follower_link + fv - fp_static) * inverse_.roller;

  double spring_on_follower;
  if (n == 7) {
    const SpringChain& c = d.chain;
    const double y4 = q[4], y5 = q[5], y6 = q[6];
    const double v4 = v[4], v5 = v[5], v6 = v[6];
    const double f4 = c.damping_N_s_per_m[3] * (v3 - v4) + c.stiffness_N_per_m[3] * (y3 - y4);
    const double f3 = c.damping_N_s_per_m[2] * (v4 - v5) + c.stiffness_N_per_m[2] * (y4 - y5);
    const double f2 = c.damping_N_s_per_m[1] * (v5 - v6) + c.stiffness_N_per_m[1] * (y5 - y6);
    const double f1 = c.damping_N_s_per_m[0] * v6 + c.stiffness_N_per_m[0] * y6;
    spring_on_follower = f4;
    acc[4] = (f4 - f3) * inverse_.chain[2];
    acc[5] = (f3 - f2) * inverse_.chain[1];
    acc[6] = (f2 - f1) * inverse_.chain[0];
  } else {
    spring_on_follower = params_.spring.stiffness_N_per_m * y3 + d.chain.total_damping_N_s_per_m * v3;
  }
  // Friction at the guide (4.15-4.17, section 7.2): the Coulomb bound
  // F_max = mu_g F_c |sin phi| = mu_g F_v |tan phi|, opposing the follower's
  // velocity outside the stick band. Inside it (R36) the force that holds
  // the follower, `free` plus M_f y3' / tau (which brings a velocity left in
  // the band to zero over tau), as far as F_max allows; beyond F_max the
  // follower breaks away at F_max, the way `free` pushes it.
  const double free = follower_link - spring_on_follower - work_load_N(theta);
  const double friction_max = d.friction_factor * fv * std::abs(tan_phi);
  const GuideFriction gf = guide_friction(free, friction_max, v3, d.follower_mass_kg,
                                          frozen ? &frozen->friction : nullptr);
  const double friction = gf.force_N;
  if (found) *found = Mode{g0 > 0.0, gf.mode};
  const double y3_acc = (free - friction) * inverse_.follower;

  acc[0] = theta_acc;
  acc[1] = y1_acc;
  acc[2] = y2_acc;
  acc[3] = y3_acc;

  out.vertical_N = fv;
  out.friction_N = friction;
  out.torque_N_m = torque;
  out.follower_accel_m_per_s2 = y3_acc;
  out.spring_N = spring_on_follower;
}

}  // namespace coscad
