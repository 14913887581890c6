#include "reference/modal_analysis.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace coscad {
namespace {

// A chain of point masses joined by springs; springs[i] joins mass i-1 and
// mass i (mass -1 is the ground); `tail` joins the last mass to the ground.
std::vector<double> chain_frequencies(const std::vector<double>& masses, const std::vector<double>& springs,
                                      double tail) {
  const Eigen::Index n = static_cast<Eigen::Index>(masses.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n), k = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    m(i, i) = masses[i];
    k(i, i) += springs[i];
    if (i > 0) {
      k(i - 1, i - 1) += springs[i];
      k(i - 1, i) -= springs[i];
      k(i, i - 1) -= springs[i];
    }
  }
  k(n - 1, n - 1) += tail;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  std::vector<double> w;
  for (Eigen::Index i = 0; i < n; ++i) w.push_back(std::sqrt(solver.eigenvalues()(i)));
  return w;  // Eigen returns eigenvalues in increasing order
}

// A chain's matrix of elements joining mass i-1 and i (mass -1 the
// ground), with `tail` joining the last mass to the ground.
Eigen::MatrixXd chain_matrix(const std::vector<double>& links, double tail) {
  const Eigen::Index n = static_cast<Eigen::Index>(links.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    k(i, i) += links[i];
    if (i > 0) {
      k(i - 1, i - 1) += links[i];
      k(i - 1, i) -= links[i];
      k(i, i - 1) -= links[i];
    }
  }
  k(n - 1, n - 1) += tail;
  return k;
}

}  // namespace

std::vector<TranslationalMode> translational_modes(const CamFollowerSystem& sys) {
  const CamFollowerParameters& p = sys.parameters();
  const DerivedProperties& d = sys.derived();
  std::vector<double> masses{d.total_mass_kg, p.follower.roller_mass_kg, d.follower_mass_kg};
  std::vector<double> springs{p.camshaft.transverse_stiffness_N_per_m, d.contact_stiffness_base_N_per_m,
                              p.follower.stiffness_N_per_m};
  std::vector<double> dampers{p.camshaft.transverse_damping_N_s_per_m, 0.0, d.follower_damping_N_s_per_m};
  double k_tail = p.spring.stiffness_N_per_m, c_tail = d.chain.total_damping_N_s_per_m;
  if (sys.surge()) {
    const SpringChain& c = d.chain;
    masses.insert(masses.end(), {c.mass_kg[2], c.mass_kg[1], c.mass_kg[0]});
    springs.insert(springs.end(), {c.stiffness_N_per_m[3], c.stiffness_N_per_m[2], c.stiffness_N_per_m[1]});
    dampers.insert(dampers.end(), {c.damping_N_s_per_m[3], c.damping_N_s_per_m[2], c.damping_N_s_per_m[1]});
    k_tail = c.stiffness_N_per_m[0];
    c_tail = c.damping_N_s_per_m[0];
  }
  const Eigen::Index n = static_cast<Eigen::Index>(masses.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) m(i, i) = masses[static_cast<std::size_t>(i)];
  const Eigen::MatrixXd k = chain_matrix(springs, k_tail), c = chain_matrix(dampers, c_tail);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  std::vector<TranslationalMode> modes;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::VectorXd phi = solver.eigenvectors().col(j);
    const double w = std::sqrt(solver.eigenvalues()(j));
    const double mass = phi.dot(m * phi);
    TranslationalMode mode{w, phi.dot(c * phi) / (2.0 * w * mass), 0};
    double most = -1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double energy = m(i, i) * phi(i) * phi(i);
      if (energy > most) most = energy, mode.dominant = static_cast<std::size_t>(i);
    }
    modes.push_back(mode);
  }
  return modes;
}

std::vector<double> translational_modal_frequencies(const CamFollowerSystem& sys) {
  const CamFollowerParameters& p = sys.parameters();
  const DerivedProperties& d = sys.derived();
  std::vector<double> masses{d.total_mass_kg, p.follower.roller_mass_kg, d.follower_mass_kg};
  std::vector<double> springs{p.camshaft.transverse_stiffness_N_per_m, d.contact_stiffness_base_N_per_m,
                              p.follower.stiffness_N_per_m};
  if (!sys.surge()) return chain_frequencies(masses, springs, p.spring.stiffness_N_per_m);
  const SpringChain& c = d.chain;
  masses.insert(masses.end(), {c.mass_kg[2], c.mass_kg[1], c.mass_kg[0]});
  springs.insert(springs.end(), {c.stiffness_N_per_m[3], c.stiffness_N_per_m[2], c.stiffness_N_per_m[1]});
  return chain_frequencies(masses, springs, c.stiffness_N_per_m[0]);
}

std::array<double, 3> spring_chain_modal_frequencies(const SpringParameters& spring) {
  const SpringChain c = make_spring_chain(spring);
  // Follower held: K4 ties y4 to a fixed point, as K1 ties y6.
  const std::vector<double> w = chain_frequencies({c.mass_kg[2], c.mass_kg[1], c.mass_kg[0]},
                                                  {c.stiffness_N_per_m[3], c.stiffness_N_per_m[2],
                                                   c.stiffness_N_per_m[1]},
                                                  c.stiffness_N_per_m[0]);
  return {w[0], w[1], w[2]};
}

}  // namespace coscad
