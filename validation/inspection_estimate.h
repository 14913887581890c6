// The inspection-like lift error's parameters (amplitude A, correlation
// length l; reference/inspection_like_error.h) estimated from the thesis's
// own numbers for its measured cam (docs/model.md section 9.6): the maximum
// rate of deviation in the header of Table 6.12 (0.001825 mm/deg) and
// Table 6.12's rows, the follower acceleration's RMS deviation and peak
// deviations of the seven motions, all from one unknown error.
//
// Summary statistics of one table (seven motions m):
//   s1 = ln DEVN,  s2 = mean_m ln RMS_m,  s3 = mean_m (ln peak_rise_m + ln peak_return_m) / 2
// Synthetic likelihood (Wood 2010) on a grid of (A, l): at every grid point
// the same R realisations (lift_error.seed = seed .. seed + R - 1: common
// random numbers, so the surface is smooth in the parameters) give the mean
// mu and covariance S of (s1, s2, s3), and
//   ln L(A, l) = -1/2 (s - mu)^T S^-1 (s - mu) - 1/2 ln det S.
// The estimate maximises ln L over the grid, refined per parameter by the
// parabola through the profile's maximum and its neighbours; the 95 %
// interval of each parameter is where its profile ln L (maximised over the
// other) lies within chi2_1(0.95)/2 = 1.92 of the maximum, interpolated
// linearly between grid points (an end at the grid's edge is reported as
// such).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/case.h"
#include "engine/montecarlo.h"

namespace coscad {

// The thesis's statement in the header of Tables 6.12-6.14.
inline constexpr double kThesisInspectionDevnMmPerDeg = 0.001825;

struct InspectionLikeModel {
  ErrorCorrelation correlation = ErrorCorrelation::squared_exponential;
  double amplitude_m = 1e-6;
  double correlation_deg = 1.5;
};

// `base` with lift_error.mode = inspection_like at `model`.
Case with_inspection_like(const Case& base, const InspectionLikeModel& model);

// Realisations seed .. seed + n - 1 of every thesis motion (thesis order,
// reference/motion/motion_law.h: thesis_motion_names): runs[motion][r].
// Throws when a realisation is refused (an undercut cam) so that the
// realisations of the motions stay aligned.
std::vector<std::vector<CriteriaSample>> inspection_like_runs(const Case& base, const InspectionLikeModel& model,
                                                              std::size_t n, std::uint64_t seed);

// Table 6.12's numbers of one error: DEVN and per motion (thesis order)
// the RMS and the peak deviations on the rise and the return [m/s^2].
struct AccelerationTable {
  double devn_mm_per_deg = 0.0;
  std::array<double, 7> rms{}, peak_rise{}, peak_return{};
};

// Of realisation r of inspection_like_runs.
AccelerationTable acceleration_table(const std::vector<std::vector<CriteriaSample>>& runs, std::size_t r);

// The thesis's: data/thesis/table_6_12.csv (under `data_dir`) and the DEVN
// of its header.
AccelerationTable thesis_acceleration_table(const std::string& data_dir);

std::array<double, 3> summary_statistics(const AccelerationTable& t);

struct EstimateGrid {
  ErrorCorrelation correlation = ErrorCorrelation::squared_exponential;
  std::vector<double> amplitude_m;      // increasing
  std::vector<double> correlation_deg;  // increasing
  std::size_t realisations = 12;
  std::uint64_t seed = 1;
};

// mu and S at every grid point, index i * correlation_deg.size() + j for
// amplitude i and correlation length j.
struct GridSimulation {
  EstimateGrid grid;
  std::vector<std::array<double, 3>> mean;
  std::vector<std::array<double, 9>> covariance;
};

GridSimulation simulate_grid(const Case& base, const EstimateGrid& grid,
                             const std::function<void(const std::string&)>& progress = {});

struct ParameterInterval {
  double estimate = 0.0, low = 0.0, high = 0.0;
  bool low_at_edge = false, high_at_edge = false;  // the interval reaches the grid's edge
  bool contains(double x) const { return low <= x && x <= high; }
};

struct InspectionEstimate {
  ParameterInterval amplitude_m, correlation_deg;
  double max_log_likelihood = 0.0;
  std::vector<double> log_likelihood;  // per grid point
};

InspectionEstimate estimate_parameters(const GridSimulation& simulation, const AccelerationTable& observed);

// "1.02e-06 m (0.93e-06 to 1.11e-06)" with ">=" / "<=" where an end is the grid's.
std::string format_interval(const ParameterInterval& p, const char* unit);

}  // namespace coscad
