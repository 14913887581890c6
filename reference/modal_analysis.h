// Modal analysis of the translational system (docs/model.md section 13.2;
// thesis section 5.5: "The natural
// frequencies ... were also checked through a modal analysis for the
// translational system"), linearised about the lower dwell where
// phi = 0 and the contact stiffness is K_h on the base circle.
//
// Undamped free vibration M q'' + K q = 0 of q = (y1, y2, y3, y4, y5, y6)
// (or (y1, y2, y3) without surge): M = diag(M_c, M_r, M_f, M3, M2, M1) and
//   K_vs: y1-ground, K_h: y1-y2, K_f: y2-y3, K4: y3-y4, K3: y4-y5,
//   K2: y5-y6, K1: y6-ground   (without surge: K_rs y3-ground).
// Frequencies from Eigen's GeneralizedSelfAdjointEigenSolver (K v = w^2 M v).
#pragma once

#include <array>
#include <vector>

#include "reference/cam_follower_system.h"

namespace coscad {

// Translational modal frequencies, ascending [rad/s].
std::vector<double> translational_modal_frequencies(const CamFollowerSystem& system);

// A translational mode with its damping: the undamped frequency, the modal
// damping ratio zeta = phi^T C phi / (2 w phi^T M phi) of the viscous
// dampers (C_vs: y1-ground, C_f: y2-y3, the chain's C4..C1 or C_rs
// y3-ground; the contact has none), and the coordinate with the largest
// share of the mode's kinetic energy (0: y1, 1: y2, 2: y3, 3..5: y4..y6).
struct TranslationalMode {
  double frequency_rad_per_s;
  double damping_ratio;
  std::size_t dominant;
};
// Ascending in frequency; the frequencies are translational_modal_frequencies'.
std::vector<TranslationalMode> translational_modes(const CamFollowerSystem& system);

// The three-mass spring chain alone with the follower held (A.11), by the
// same eigensolver, ascending [rad/s]; A.12 says 2, 4, 6 sqrt(K0/M0).
std::array<double, 3> spring_chain_modal_frequencies(const SpringParameters& spring);

}  // namespace coscad
