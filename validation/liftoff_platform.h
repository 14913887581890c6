// The analytic lift-off case of the solver checks, one definition
// for the liftoff study (validation/liftoff_study.cc) and the CVODE test: a
// mass resting on a platform that moves as z = A sin(W t), A W^2 = 4 g,
// feels N = m (g - W^2 z) and separates when N falls through zero, at
// t* = asin(g / (A W^2)) / W. In flight it falls freely.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

namespace coscad::liftoff {

constexpr double kGravity = 9.81;                       // m/s^2
constexpr double kAmplitude = 0.01;                     // m
constexpr double kOmega = 2.0 * std::numbers::pi * 10;  // rad/s

inline double separation_time_s() { return std::asin(kGravity / (kAmplitude * kOmega * kOmega)) / kOmega; }

// State (z, z'), starting on the platform at z = 0 with its speed A W.
inline std::vector<double> initial_state() { return {0.0, kAmplitude * kOmega}; }

// The mass in contact moves with the platform; `contact` is cleared by the
// caller's event handler at lift-off.
struct Platform {
  const bool* contact;
  std::size_t size() const { return 2; }
  void rhs(double, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[1];
    dx[1] = *contact ? -kOmega * kOmega * x[0] : -kGravity;
  }
};

// The event function: N/m while in contact, a constant 1 (no root) after.
inline double contact_force_per_mass(bool contact, std::span<const double> x) {
  return contact ? kGravity - kOmega * kOmega * x[0] : 1.0;
}

}  // namespace coscad::liftoff
