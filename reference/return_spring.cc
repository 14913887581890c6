#include "reference/return_spring.h"

#include <cmath>

namespace coscad {

SpringChain make_spring_chain(const SpringParameters& sp) {
  const double m0 = 0.5 * sp.mass_kg;
  const double k0 = sp.stiffness_N_per_m;
  SpringChain c{};
  c.mass_kg = {8.0 / 15.0 * m0, 4.0 / 9.0 * m0, 8.0 / 15.0 * m0};
  c.stiffness_N_per_m = {16.0 / 5.0 * k0, 16.0 / 3.0 * k0, 16.0 / 3.0 * k0, 16.0 / 5.0 * k0};
  c.total_damping_N_s_per_m = sp.damping_ratio * 2.0 * std::sqrt(2.0 * sp.stiffness_N_per_m * sp.mass_kg);
  for (int i = 0; i < 4; ++i) {
    c.damping_N_s_per_m[i] = sp.damping_split == SpringDampingSplit::stiffness_proportional
                                 ? c.total_damping_N_s_per_m * c.stiffness_N_per_m[i] / k0
                                 : 4.0 * c.total_damping_N_s_per_m;
  }
  return c;
}

double spring_moving_mass_kg(const SpringParameters& sp) {
  if (!sp.surge) return sp.mass_kg * sp.irs0_lumped_mass_fraction;
  const SpringChain c = make_spring_chain(sp);
  const std::array<double, 3> r = spring_chain_static_shape(c);
  double moving = 0.0;
  for (std::size_t i = 0; i < 3; ++i) moving += c.mass_kg[i] * r[i] * r[i];
  return moving;
}

std::array<double, 3> spring_chain_static_shape(const SpringChain& c) {
  // The springs in series share one force, so the displacement at a mass is
  // the compliance between it and the ground over the whole compliance.
  // Masses 0..2 (M1..M3) sit after springs 1..3.
  double total = 0.0;
  for (double k : c.stiffness_N_per_m) total += 1.0 / k;
  std::array<double, 3> r{};
  double to_ground = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    to_ground += 1.0 / c.stiffness_N_per_m[i];
    r[i] = to_ground / total;
  }
  return r;
}

std::array<double, 3> spring_chain_closed_form_modes(const SpringParameters& sp) {
  const double w = std::sqrt(sp.stiffness_N_per_m / (0.5 * sp.mass_kg));
  return {2.0 * w, 4.0 * w, 6.0 * w};
}

}  // namespace coscad
