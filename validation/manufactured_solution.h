// Manufactured solutions for the whole seven-degree-of-freedom model
// (Roache's method of manufactured solutions; P. J. Roache, "Code
// verification by the method of manufactured solutions", J. Fluids Eng. 124
// (2002) 4-10).
//
// A smooth trajectory x*(t) is chosen for all seven coordinates and their
// velocities over the middle of the first rise (cam angle 50 to 130 degrees
// of the 30-150 degree rise of the basic data), in contact, with the
// curvature-dependent K_h, guide friction (y3' > 0 throughout) and the
// return-spring chain (surge) active:
//   theta*(t) = w t + a0 sin(7 w t)
//   y1*(t)    = a1 sin(11 w t)
//   y2*(t)    = s(theta*) + y1* - a2 sin(13 w t)        (contact deflection a2 sin)
//   y3*(t)    = s(theta*) + a3 sin(9 w t)
//   y4..6*(t) = (3/4, 1/2, 1/4) s(theta*) + a4 sin(5, 6, 4 w t)
// The residual of the model's equations along x*,
//   S(t) = dx*/dt - f_doc(t, x*(t)),
// is added as a source term, so x* solves dx/dt = f(t, x) + S(t) exactly.
// f_doc is the documented system (the equations of
// reference/cam_follower_system.h, K_h of (4.8)-(4.11) through
// contact_stiffness() at the profile's radius of curvature) written here
// again, apart from the model's right-hand side: an integration of the
// model's f plus S then reproduces x* only to the extent that the model's
// f equals the documented one, and the integrators are convergent.
//
// The source lives here, in validation code: the model never sees it.
// ManufacturedSystem wraps the model (its rhs, then + S). Specified in
// docs/model.md section 17.2.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"
#include "reference/cam_follower_system.h"

namespace coscad {

class ManufacturedSolution {
 public:
  // The model must have surge (seven degrees of freedom) and a rise over
  // 50-130 degrees; throws InputError otherwise.
  explicit ManufacturedSolution(const CamFollowerSystem& system);

  double t_begin() const { return t_begin_; }
  double t_end() const { return t_end_; }

  // x*(t), 14 values.
  std::array<double, 14> state(double t) const;
  // The source S(t) = dx*/dt - f_doc(t, x*(t)) (zero on the position rows).
  std::array<double, 14> source(double t) const;
  // The unclamped vertical contact force g0 of the documented equations at
  // (q0, q1, q2) = (theta, y1, y2) [N].
  double contact_force_N(std::span<const double> x) const;
  // dv/dt of the documented equations at (t, x) into a[0..7).
  void documented_accelerations(double t, std::span<const double> x, double* a) const;

 private:
  // x* and its first and second time derivatives of the positions.
  void positions(double t, double* q, double* dq, double* d2q) const;

  const CamFollowerSystem& system_;
  double t_begin_ = 0.0, t_end_ = 0.0;
};

// The model's right-hand side plus the manufactured source (OdeSystem).
struct ManufacturedSystem {
  const CamFollowerSystem* model;
  const ManufacturedSolution* solution;
  std::size_t size() const { return model->size(); }
  void rhs(double t, std::span<const double> x, std::span<double> dxdt) const;
};

// `coscad study manufactured`: the case (spring.surge forced true) integrated
// over the manufactured interval by
//   rk4   at 0.1, 0.05, 0.025, 0.0125 deg: max error of the contact force
//         against the exact one at every step, observed orders;
//   dop853 in fixed steps of 0.4, 0.2, 0.1, 0.08 deg: max error at every
//         step end, observed orders ("dop853.fixed");
//   rk45, dop853, cvode  at rtol 1e-5..1e-9 (atol = 1e-4 rtol): max error
//         on a 0.1 deg grid, the log-log slope against rtol;
// and each at the case's own solver settings ("default"): the largest
// contact-force error relative to the largest exact contact force. "exact"
// shows what the trajectory exercises (contact force and K_h ranges, the
// smallest follower velocity) and the largest relative difference between
// the model's accelerations and the documented ones along it.
nlohmann::json manufactured_study(const Case& c);

}  // namespace coscad
