// Return spring (thesis 4.14, A.3; docs/model.md sections 4.6 and 7.4): a three-mass chain between the follower
// and the ground, or, with surge off ("IRS = 0"), a massless spring acting
// directly on the follower, which carries `irs0_lumped_mass_fraction` of M_rs
// (0 as in the thesis, parameters.h).
//
// Chain (A.3): M0 = M_rs/2, K0 = K_rs; M1 = M3 = 8/15 M0, M2 = 4/9 M0;
// K1 = K4 = 16/5 K0, K2 = K3 = 16/3 K0. y4 (M3) is next to the follower
// (K4 between them), y6 (M1) next to the ground (K1). Its modes with the
// follower held are 2, 4, 6 sqrt(K0/M0) rad/s (A.12).
// Damping (4.14): C_rs = zeta_rs 2 sqrt(2 K_rs M_rs), split over the four
// dashpots as chosen (parameters.h).
#pragma once

#include <array>

#include "reference/parameters.h"

namespace coscad {

struct SpringChain {
  // Index 0..3 is dashpot/spring 1..4 of A.3 (1 at the ground, 4 at the
  // follower); masses index 0..2 are M1, M2, M3.
  std::array<double, 4> stiffness_N_per_m;
  std::array<double, 4> damping_N_s_per_m;
  std::array<double, 3> mass_kg;
  double total_damping_N_s_per_m;  // C_rs
};

SpringChain make_spring_chain(const SpringParameters& spring);

// The spring mass that moves with the follower when the motion is slow
// against the chain's modes (a rigid follower, thesis 6.2.2): with surge the
// chain's masses moving in its static deflection shape, sum M_k r_k^2 with
// r_k the share of the follower's displacement at mass k (the low-frequency
// term of the chain's dynamic stiffness, K_rs - w^2 sum M_k r_k^2; 0.2076
// M_rs for A.3, where a continuous spring gives M_rs/3); without surge the
// lumped share irs0_lumped_mass_fraction M_rs the dynamics carry.
double spring_moving_mass_kg(const SpringParameters& spring);

// r_k of M1, M2, M3: each mass's share of the follower's displacement in
// the chain's static deflection (compliance to the ground over the whole).
std::array<double, 3> spring_chain_static_shape(const SpringChain& chain);

// The three modal frequencies 2, 4, 6 sqrt(K0/M0) [rad/s] (A.12).
std::array<double, 3> spring_chain_closed_form_modes(const SpringParameters& spring);

}  // namespace coscad
