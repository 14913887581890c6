#include "validation/inspection_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "engine/case_keys.h"
#include "reference/input_error.h"
#include "reference/motion/motion_law.h"
#include "validation/table_spec.h"

namespace coscad {

namespace {
// Half the 95 % quantile of chi-square with one degree of freedom (3.841):
// the drop of a profile log-likelihood that bounds a 95 % interval.
constexpr double kProfileDrop = 0.5 * 3.841458820694124;

double criterion(const CriteriaSample& s, const char* name) {
  const auto it = s.find(name);
  return it == s.end() ? std::nan("") : it->second;
}

// The vertex of the parabola through (x0, f0), (x1, f1), (x2, f2), kept in
// [x0, x2]; x1 itself when the three are collinear.
double parabola_vertex(double x0, double x1, double x2, double f0, double f1, double f2) {
  const double den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
  if (den == 0.0) return x1;
  const double v = x1 - 0.5 * ((x1 - x0) * (x1 - x0) * (f1 - f2) - (x1 - x2) * (x1 - x2) * (f1 - f0)) / den;
  return std::clamp(v, x0, x2);
}

// Estimate and interval of one parameter from its profile on the grid x.
ParameterInterval profile_interval(const std::vector<double>& x, const std::vector<double>& profile) {
  const std::size_t n = x.size();
  const std::size_t best = static_cast<std::size_t>(std::max_element(profile.begin(), profile.end()) - profile.begin());
  ParameterInterval p;
  p.estimate = best > 0 && best + 1 < n ? parabola_vertex(x[best - 1], x[best], x[best + 1], profile[best - 1],
                                                          profile[best], profile[best + 1])
                                        : x[best];
  const double cut = profile[best] - kProfileDrop;
  auto crossing = [&](std::size_t inside, std::size_t outside) {
    const double t = (profile[inside] - cut) / (profile[inside] - profile[outside]);
    return x[inside] + t * (x[outside] - x[inside]);
  };
  std::size_t i = best;
  while (i > 0 && profile[i - 1] >= cut) --i;
  if (i == 0) p.low = x[0], p.low_at_edge = true;
  else p.low = crossing(i, i - 1);
  i = best;
  while (i + 1 < n && profile[i + 1] >= cut) ++i;
  if (i + 1 == n) p.high = x[n - 1], p.high_at_edge = true;
  else p.high = crossing(i, i + 1);
  p.low = std::min(p.low, p.estimate), p.high = std::max(p.high, p.estimate);
  return p;
}
}  // namespace

Case with_inspection_like(const Case& base, const InspectionLikeModel& m) {
  Case c = base;
  c.lift_error.mode = LiftErrorMode::inspection_like;
  c.lift_error.correlation = m.correlation;
  c.lift_error.amplitude_m = m.amplitude_m;
  c.lift_error.correlation_deg = m.correlation_deg;
  return c;
}

std::vector<std::vector<CriteriaSample>> inspection_like_runs(const Case& base, const InspectionLikeModel& model,
                                                              std::size_t n, std::uint64_t seed) {
  std::vector<std::vector<CriteriaSample>> runs;
  for (std::string_view motion : thesis_motion_names()) {
    Case c = with_inspection_like(base, model);
    apply_assignment(c, "program.motion=" + std::string(motion));
    MonteCarloOptions o;
    o.samples = n;
    o.seed = seed;
    o.consecutive_seeds = true;
    std::vector<std::string> refused;
    runs.push_back(montecarlo_samples(c, o, &refused));
    if (!refused.empty()) {
      throw_input_error("inspection-like lift error", "realisations every motion can run (no undercut cam)",
                        std::string(motion) + ": " + refused.front());
    }
  }
  return runs;
}

AccelerationTable acceleration_table(const std::vector<std::vector<CriteriaSample>>& runs, std::size_t r) {
  AccelerationTable t;
  t.devn_mm_per_deg = criterion(runs.at(0).at(r), "max_rate_of_deviation_mm_per_deg");
  for (std::size_t m = 0; m < 7; ++m) {
    const CriteriaSample& s = runs.at(m).at(r);
    t.rms[m] = criterion(s, "rms_deviation_m_per_s2");
    t.peak_rise[m] = criterion(s, "peak_deviation_m_per_s2.rise");
    t.peak_return[m] = criterion(s, "peak_deviation_m_per_s2.return");
  }
  return t;
}

AccelerationTable thesis_acceleration_table(const std::string& data_dir) {
  const std::string file = data_dir + "/thesis/table_6_12.csv";
  const Csv csv = read_csv(file);
  auto column = [&](const char* name) {
    const auto it = std::find(csv.header.begin(), csv.header.end(), name);
    if (it == csv.header.end()) throw_input_error(file, "a column '" + std::string(name) + "'", "none");
    return static_cast<std::size_t>(it - csv.header.begin());
  };
  const std::size_t row = column("row"), rms = column("rms_deviation_m_per_s2"),
                    rise = column("peak_deviation_rise_m_per_s2"), ret = column("peak_deviation_return_m_per_s2");
  AccelerationTable t;
  t.devn_mm_per_deg = kThesisInspectionDevnMmPerDeg;
  const auto motions = thesis_motion_names();
  for (std::size_t m = 0; m < 7; ++m) {
    const auto it = std::find_if(csv.rows.begin(), csv.rows.end(), [&](const auto& r) { return r[row] == motions[m]; });
    if (it == csv.rows.end()) throw_input_error(file, "a row '" + std::string(motions[m]) + "'", "none");
    t.rms[m] = std::stod((*it)[rms]), t.peak_rise[m] = std::stod((*it)[rise]), t.peak_return[m] = std::stod((*it)[ret]);
  }
  return t;
}

std::array<double, 3> summary_statistics(const AccelerationTable& t) {
  double rms = 0.0, peak = 0.0;
  for (std::size_t m = 0; m < 7; ++m) {
    rms += std::log(t.rms[m]) / 7.0;
    peak += (std::log(t.peak_rise[m]) + std::log(t.peak_return[m])) / 14.0;
  }
  return {std::log(t.devn_mm_per_deg), rms, peak};
}

GridSimulation simulate_grid(const Case& base, const EstimateGrid& g,
                             const std::function<void(const std::string&)>& progress) {
  if (g.amplitude_m.size() < 3 || g.correlation_deg.size() < 3) {
    throw_input_error("estimate grid", "at least 3 amplitudes and 3 correlation lengths",
                      std::to_string(g.amplitude_m.size()) + " and " + std::to_string(g.correlation_deg.size()));
  }
  if (g.realisations < 5) throw_input_error("estimate realisations", "at least 5", std::to_string(g.realisations));
  GridSimulation out{g, {}, {}};
  const double r = static_cast<double>(g.realisations);
  for (double a : g.amplitude_m) {
    for (double l : g.correlation_deg) {
      if (progress) progress("estimate: A " + std::to_string(a) + " m, l " + std::to_string(l) + " deg");
      const auto runs = inspection_like_runs(base, {g.correlation, a, l}, g.realisations, g.seed);
      std::vector<std::array<double, 3>> s(g.realisations);
      std::array<double, 3> mu{};
      for (std::size_t k = 0; k < g.realisations; ++k) {
        s[k] = summary_statistics(acceleration_table(runs, k));
        for (int i = 0; i < 3; ++i) mu[i] += s[k][i] / r;
      }
      std::array<double, 9> cov{};
      for (const auto& x : s) {
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) cov[3 * i + j] += (x[i] - mu[i]) * (x[j] - mu[j]) / (r - 1.0);
        }
      }
      out.mean.push_back(mu);
      out.covariance.push_back(cov);
    }
  }
  return out;
}

InspectionEstimate estimate_parameters(const GridSimulation& sim, const AccelerationTable& observed) {
  const std::array<double, 3> s = summary_statistics(observed);
  const std::size_t na = sim.grid.amplitude_m.size(), nl = sim.grid.correlation_deg.size();
  InspectionEstimate e;
  e.log_likelihood.resize(na * nl);
  for (std::size_t p = 0; p < na * nl; ++p) {
    const auto& c = sim.covariance[p];
    // S^-1 by cofactors (S symmetric 3 x 3).
    const double c00 = c[4] * c[8] - c[5] * c[7], c01 = c[5] * c[6] - c[3] * c[8], c02 = c[3] * c[7] - c[4] * c[6];
    const double c11 = c[0] * c[8] - c[2] * c[6], c12 = c[2] * c[3] - c[0] * c[5], c22 = c[0] * c[4] - c[1] * c[3];
    const double det = c[0] * c00 + c[1] * c01 + c[2] * c02;
    if (!(det > 0.0)) {
      e.log_likelihood[p] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double d0 = s[0] - sim.mean[p][0], d1 = s[1] - sim.mean[p][1], d2 = s[2] - sim.mean[p][2];
    const double q = (c00 * d0 * d0 + c11 * d1 * d1 + c22 * d2 * d2 + 2.0 * (c01 * d0 * d1 + c02 * d0 * d2 + c12 * d1 * d2)) / det;
    e.log_likelihood[p] = -0.5 * q - 0.5 * std::log(det);
  }
  std::vector<double> log_a(na), prof_a(na, -std::numeric_limits<double>::infinity()),
      prof_l(nl, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < na; ++i) {
    log_a[i] = std::log(sim.grid.amplitude_m[i]);
    for (std::size_t j = 0; j < nl; ++j) {
      prof_a[i] = std::max(prof_a[i], e.log_likelihood[i * nl + j]);
      prof_l[j] = std::max(prof_l[j], e.log_likelihood[i * nl + j]);
    }
  }
  e.max_log_likelihood = *std::max_element(prof_a.begin(), prof_a.end());
  e.amplitude_m = profile_interval(log_a, prof_a);
  e.amplitude_m.estimate = std::exp(e.amplitude_m.estimate);
  e.amplitude_m.low = std::exp(e.amplitude_m.low), e.amplitude_m.high = std::exp(e.amplitude_m.high);
  e.correlation_deg = profile_interval(sim.grid.correlation_deg, prof_l);
  return e;
}

std::string format_interval(const ParameterInterval& p, const char* unit) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3g %s (95 %%: %s%.3g to %s%.3g)", p.estimate, unit, p.low_at_edge ? "<=" : "",
                p.low, p.high_at_edge ? ">=" : "", p.high);
  return buf;
}

}  // namespace coscad
