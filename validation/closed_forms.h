// Textbook closed forms against the model in configurations that reduce to
// them (studies of the "analytic" suite; docs/model.md section 17.1).
//
//   rigid_jump          the rigid-follower jump speed. A rigid follower of
//                       mass M held on the cam by a spring of rate k and
//                       preload F0 keeps contact while F0 + k s + M s'' w^2 >= 0
//                       (s'' per rad^2), so it jumps first at
//                         w_rigid = min over s'' < 0 of sqrt((F0 + k s) / (-M s''))
//                       (e.g. R. L. Norton, "Cam Design and Manufacturing
//                       Handbook", ch. 10; the thesis's own criterion 6.3 in the
//                       rigid limit). Against `jump-speed` as the follower,
//                       contact and shaft stiffnesses are raised 1, 10, 100 and
//                       1000 times (friction, surge and spring damping off,
//                       F0 = K_rs delta_rs, k = K_rs, M = M_r + M_f), for the
//                       seven thesis motions. The five with continuous
//                       acceleration converge to w_rigid; parabolic and simple
//                       harmonic motion have steps in s'' that ring the follower
//                       (an undamped step response overshoots by the whole
//                       step, whatever the stiffness), so their elastic onset
//                       stays below w_rigid.
//   residual_vibration  an undamped single-degree-of-freedom follower after a
//                       rise of duration T. With e = y - kappa s the deviation
//                       from the quasi-static lift, e'' + wn^2 e = -kappa s''(t),
//                       starting at rest, the free vibration after the rise has
//                       amplitude (Duhamel's integral)
//                         A = (kappa / wn) |integral_0^T s''(t) exp(-i wn t) dt|.
//                       For the cycloidal rise s = h (u - sin(2 pi u) / (2 pi)):
//                         A / (kappa h) = |sin(pi r)| / (pi r |r^2 - 1|),
//                       r = wn T / (2 pi) the rise duration in natural periods
//                       (derived in closed_forms.cc); for a polynomial rise
//                       s = h P(u), integrating by parts to the end,
//                         A / (kappa h) = (1/b) |e^{-ib} sum_k P^(k+2)(1) / (ib)^(k+1)
//                                               - sum_k P^(k+2)(0) / (ib)^(k+1)|,
//                       b = wn T (3-4-5: P = 10u^3 - 15u^4 + 6u^5). The model
//                       reduces to it with surge, friction and damping off, a
//                       soft follower link K_f (wn^2 = (K_f + K_rs) / M_f,
//                       kappa = K_f / (K_f + K_rs)) and contact, shaft and
//                       torsion 100 times stiffer, so that the roller follows
//                       the lift; A is read on the upper dwell of the first
//                       cycle as sqrt((y3'' / wn^2)^2 + (y3' / wn)^2).
//   spring_modes        the three-mass return spring's modes (A.12, 2, 4 and 6
//                       sqrt(K0/M0)) beside the continuous spring's exact
//                       fixed-fixed modes n pi sqrt(K_rs / M_rs), with the
//                       discretisation error of each (a figure to read).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

nlohmann::json rigid_jump_study(const Case& c);
nlohmann::json residual_vibration_study(const Case& c);
nlohmann::json spring_modes_study(const Case& c);

// The closed forms themselves (dimensionless A / (kappa h)), r = wn T / (2 pi).
double cycloidal_residual_amplitude(double r);
double polynomial_345_residual_amplitude(double r);

}  // namespace coscad
