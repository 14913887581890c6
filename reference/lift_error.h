// Manufacturing lift error (thesis 4.5, 5.3, A.2; docs/model.md section 9).
//
// Simulated: at cam angles theta_k = k Delta (Delta divides 360 degrees) the
// discrete lift is ideal lift + mean size error + waviness (4.23):
//   mean_k   = tol phi(theta_k) / phi_max        (signed, positive on a rise)
//   waviness ~ N(0, sigma_k^2) truncated at 3 sigma_k,
//              sigma_k = waviness SD on rises and returns, the dwell SD on dwells
// and the Reinsch smoothing spline (4.25-4.28, delta y_k = sigma_k, parameter
// SM) fitted to that whole discrete lift drives the dynamics. The point at
// 360 degrees repeats the one at 0, so the error is periodic.
// Inspection: a measured error table, splined on its own (SM, default 0)
// and added to the ideal lift (section 5.3 (a)).
// "Max rate of deviation" (Tables 6.5-6.19, DEVN) is the largest slope, in
// mm/deg, of the lift error function: machined lift minus ideal lift. For a
// simulated error that is the spline of (reference ideal + error) minus the
// reference ideal, the reference being the cam that shaped the error
// (`lift_error.reference_motion`), so one realisation has one rate for every
// motion; at large SM it includes how far the fit smooths the lift itself,
// which is what Table 6.18's SM = 100 row shows (0.000546 mm/deg, above the
// 0.000426 of the size error alone). For inspection data it is the slope of
// the error spline itself.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "reference/cam_program.h"
#include "reference/kinematics.h"
#include "reference/random_normal.h"
#include "reference/smoothing_spline.h"

namespace coscad {

struct LiftErrorSpec {
  double size_tolerance_m = 0.127e-4;     // maximum of the mean size error
  double waviness_sd_m = 0.762e-6;        // on rises and returns
  double waviness_sd_dwell_m = 0.020e-6;  // on dwells
  double interval_deg = 2.0;              // Delta
  double smoothing = 35.0;                // SM
  std::uint64_t seed = 1;
  NormalGenerator generator = NormalGenerator::mt19937_64;
};

// Error at discrete cam angles 0 .. 2 pi inclusive, with the delta y of (4.26).
struct DiscreteLiftError {
  std::vector<double> angle_rad;
  std::vector<double> error_m;
  std::vector<double> sd_m;
};

// One realisation. `shape` gives the pressure angle that shapes the mean and
// the segment kinds that choose sigma (the thesis reuses one realisation for
// every motion: pass the same shape for all of them).
DiscreteLiftError simulate_lift_error(const CamProgram& shape, const CamGeometry& geometry,
                                      const LiftErrorSpec& spec);

// A 2 pi periodic lift given by a smoothing spline over [0, 2 pi] plus an
// optional ideal program (lift = ideal + spline, for inspection data).
class SplineLift final : public LiftProfile {
 public:
  SplineLift(SmoothingSpline spline, std::shared_ptr<const CamProgram> added_ideal);
  LiftValues at(double theta_rad) const override;  // d3s is not provided (0)
  std::vector<double> acceleration_discontinuities() const override;

 private:
  SmoothingSpline spline_;
  std::shared_ptr<const CamProgram> ideal_;
};

struct MachinedLift {
  std::shared_ptr<const LiftProfile> lift;  // drives the dynamics
  DiscreteLiftError knots;                  // the discrete error
  double max_rate_of_deviation_mm_per_deg;  // of the lift error function (above)
};

// Simulated: the spline of the whole discrete lift (ideal + error at the
// knots) drives the dynamics; the rate of deviation is of the error function
// of `reference` (the cam whose pressure angle and segments shaped the error;
// pass `ideal` itself when the error was shaped by the same program).
MachinedLift simulated_machined_lift(std::shared_ptr<const CamProgram> ideal,
                                     std::shared_ptr<const CamProgram> reference, const DiscreteLiftError& error,
                                     double smoothing);

// Inspection: the spline of the error alone, added to the ideal lift.
MachinedLift inspection_machined_lift(std::shared_ptr<const CamProgram> ideal, const DiscreteLiftError& error,
                                      double smoothing);

// Largest |S'| of a spline over its knots, exactly (S' is quadratic per piece).
double max_abs_slope(const SmoothingSpline& spline);

// Largest |S'(x) - s'(x)| over the spline's knot range, s' the ideal lift's
// slope: sampled 32 times per knot interval, then refined by Brent's search
// (Boost.Math) around every sample within 1 % of the largest (S' - s' is smooth
// inside a piece; the slope of every motion law is continuous).
double max_abs_slope_difference(const SmoothingSpline& spline, const LiftProfile& ideal);

// What every realisation of one simulated error shares, computed once: the
// knots with each one's mean and sigma (from the shape's pressure angle and
// segments), the ideal's and the shape's lift at the knots, and the shape's
// slope at max_abs_slope_difference's sample points. draw() and machine()
// return what simulate_lift_error and simulated_machined_lift(ideal, shape,
// ...) return for the same inputs, to the bit; only the normal draws, the
// spline fit and the rate's search are made per realisation.
class SimulatedLiftErrorPlan {
 public:
  SimulatedLiftErrorPlan(std::shared_ptr<const CamProgram> ideal, std::shared_ptr<const CamProgram> shape,
                         const CamGeometry& geometry, const LiftErrorSpec& spec);
  // simulate_lift_error(*shape, geometry, spec) with spec.seed = seed and
  // spec.generator = generator.
  DiscreteLiftError draw(std::uint64_t seed, NormalGenerator generator) const;
  // simulated_machined_lift(ideal, shape, error, smoothing) for an error
  // drawn by draw().
  MachinedLift machine(const DiscreteLiftError& error, double smoothing) const;

 private:
  std::shared_ptr<const CamProgram> ideal_, shape_;
  DiscreteLiftError mean_;                       // the error's mean at the knots, with sigma
  std::vector<double> ideal_lift_, shape_lift_;  // s at the knots
  std::vector<double> shape_slope_;              // s' at the rate's sample points
};

// Mean (4.21) and variance (4.22) of several measured realisations at each
// angle (all on the same angles; at least two realisations).
struct InspectionStatistics {
  std::vector<double> angle_rad;
  std::vector<double> mean_m;
  std::vector<double> variance_m2;
};
InspectionStatistics inspection_statistics(const std::vector<double>& angle_rad,
                                           const std::vector<std::vector<double>>& realisations_m);

// A new realisation drawn from those statistics: mean + sqrt(variance) Y,
// Y standard normal truncated at 3 (as for the simulated waviness).
DiscreteLiftError draw_realisation(const InspectionStatistics& stats, std::uint64_t seed,
                                   NormalGenerator generator, double sd_for_spline_m);

}  // namespace coscad
