#include "validation/studies.h"

#include "validation/closed_forms.h"
#include "validation/liftoff_study.h"
#include "validation/manufactured_solution.h"
#include "validation/precision_study.h"
#include "validation/run_cache.h"
#include "validation/table_rounding_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/jump_speed.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "reference/random_normal.h"
#include "engine/run.h"
#include "reference/input_error.h"
#include "reference/modal_analysis.h"
#include "reference/motion/motion_law.h"
#include "reference/theoretical_characteristics.h"

namespace coscad {
namespace {

Case with(const Case& base, std::initializer_list<std::string> settings) {
  Case c = base;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

// Contact force of the reported cycle: the quantity the tables are about,
// and smoother than the follower acceleration, which carries the roller
// mode (~1.1e5 rad/s) that is far from RK4's asymptotic range at 0.2 deg.
std::vector<double> contact_force(const SimulationResult& r) {
  std::vector<double> a;
  a.reserve(r.cycle.size());
  for (const SystemSample& s : r.cycle) a.push_back(s.contact_force_N);
  return a;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}


// The contact forces and torques compared between step sizes.
std::vector<double> headline(const Criteria& c) {
  std::vector<double> v;
  for (const auto* o : {&c.contact_force_rise_max_N, &c.contact_force_rise_min_N, &c.contact_force_upper_dwell_max_N,
                        &c.contact_force_return_max_N, &c.contact_force_return_min_N, &c.cam_torque_rise_max_N_m,
                        &c.cam_torque_return_min_N_m}) {
    if (o->has_value()) v.push_back(**o);
  }
  return v;
}

// Frequency [rad/s] of the oscillation of `y` about its mean between
// samples [first, last), from the span between the first and last zero
// crossing (linear interpolation) and their count.
double crossing_frequency(const std::vector<double>& t, const std::vector<double>& y) {
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  std::vector<double> crossings;
  for (std::size_t i = 1; i < y.size(); ++i) {
    const double a = y[i - 1] - mean, b = y[i] - mean;
    if ((a < 0.0) != (b < 0.0)) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
  }
  if (crossings.size() < 3) return std::nan("");
  return std::numbers::pi * static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
}

}  // namespace

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

nlohmann::json solvers_study(const Case& c) {
  const SimulationResult rk4 =
      simulate_case(with(c, {"solver.method=rk4", "solver.step_deg=0.025", "solver.output_step_deg=0.1"}));
  const SimulationResult rk45 = simulate_case(with(c, {"solver.method=rk45", "solver.rtol=1e-8"}));
  const SimulationResult cvode = simulate_case(with(c, {"solver.method=cvode", "solver.rtol=1e-8"}));
  const SimulationResult dop853 = simulate_case(with(c, {"solver.method=dop853", "solver.rtol=1e-8"}));
  // DOP853's contact-force trace against RK45's and CVODE's on the common
  // 0.1 deg grid: the largest difference relative to the largest force.
  const std::vector<double> f853 = contact_force(dop853);
  double f_max = 0.0;
  for (double f : f853) f_max = std::max(f_max, std::abs(f));
  return {{"rk4", simulation_to_json(rk4)},
          {"rk45", simulation_to_json(rk45)},
          {"cvode", simulation_to_json(cvode)},
          {"dop853", simulation_to_json(dop853)},
          {"trace", {{"dop853_vs_rk45_relative", max_difference(f853, contact_force(rk45)) / f_max},
                     {"dop853_vs_cvode_relative", max_difference(f853, contact_force(cvode)) / f_max}}}};
}

nlohmann::json convergence_study(const Case& c) {
  nlohmann::json j;
  // RK4 by step halving on the common 0.2 degree grid.
  const std::vector<double> steps{0.2, 0.1, 0.05, 0.025};
  std::vector<std::vector<double>> traces;
  for (double h : steps) {
    traces.push_back(contact_force(simulate_case(
        with(c, {"solver.method=rk4", "solver.step_deg=" + format_number(h), "solver.output_step_deg=0.2"}))));
  }
  nlohmann::json differences = nlohmann::json::array(), orders = nlohmann::json::array();
  std::vector<double> d;
  for (std::size_t i = 0; i + 1 < traces.size(); ++i) d.push_back(max_difference(traces[i], traces[i + 1]));
  for (double x : d) differences.push_back(x);
  for (std::size_t i = 0; i + 1 < d.size(); ++i) orders.push_back(std::log2(d[i] / d[i + 1]));
  j["rk4"] = {{"steps_deg", steps},
              {"max_difference_N", differences},
              {"observed_order", orders},
              {"finest_observed_order", orders.back()},
              {"order", 4}};

  // Adaptive solvers: error against tolerance.
  const std::vector<double> reference = contact_force(
      simulate_case(with(c, {"solver.method=rk45", "solver.rtol=1e-12", "solver.atol=1e-16", "solver.output_step_deg=0.2"})));
  const std::vector<double> tolerances{1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  for (const char* method : {"rk45", "cvode"}) {
    std::vector<double> errors;
    for (double rtol : tolerances) {
      errors.push_back(max_difference(
          reference, contact_force(simulate_case(with(c, {std::string("solver.method=") + method,
                                                         "solver.rtol=" + format_number(rtol),
                                                         "solver.atol=" + format_number(rtol * 1e-4),
                                                         "solver.output_step_deg=0.2"})))));
    }
    j[method] = {{"rtol", tolerances}, {"max_error_N", errors}, {"slope", log_log_slope(tolerances, errors)}};
  }
  return j;
}

nlohmann::json step_table_study(const Case& c) {
  nlohmann::json table = nlohmann::json::object();
  for (std::string_view motion : thesis_motion_names()) {
    const Case m = with(c, {"program.motion=" + std::string(motion)});
    // Each run reports on its own integration grid, as the thesis's did.
    const Criteria ref_c =
        shared_simulation(with(m, {"solver.step_deg=0.025", "solver.output_step_deg=0.025"})).criteria;
    const std::vector<double> ref = headline(ref_c);
    nlohmann::json row;
    for (double h : {0.2, 0.1, 0.05}) {
      const Criteria c_h = shared_simulation(with(m, {"solver.step_deg=" + format_number(h),
                                                      "solver.output_step_deg=" + format_number(h)}))
                               .criteria;
      const std::vector<double> v = headline(c_h);
      double worst = 0.0;
      for (std::size_t i = 0; i < std::min(v.size(), ref.size()); ++i) {
        if (ref[i] != 0.0) worst = std::max(worst, std::abs(v[i] - ref[i]) / std::abs(ref[i]));
      }
      std::string step = "step_" + format_number(h) + "_deg";  // step_0_1_deg: no dot in a JSON name
      std::replace(step.begin(), step.end(), '.', '_');
      row[step] = {{"forces_torques_max_relative_change", worst},
                   {"rms_relative_change", std::abs(c_h.rms_deviation_m_per_s2 - ref_c.rms_deviation_m_per_s2) /
                                               ref_c.rms_deviation_m_per_s2}};
    }
    table[std::string(motion)] = row;
  }
  return {{"reference_step_deg", 0.025}, {"motions", table}};
}

nlohmann::json ringing_study(const Case& c) {
  const Setup setup = resolve(c);
  const SimulationResult r = simulate(setup);
  const CamFollowerSystem& system = *setup.system;
  std::vector<double> t, accel, speed;
  for (const SystemSample& s : r.cycle) {
    if (!system.program().is_upper_dwell(s.segment)) continue;
    t.push_back(s.time_s);
    accel.push_back(s.follower_accel_m_per_s2);
    speed.push_back(s.cam_speed_rad_per_s);
  }
  if (t.empty()) throw_input_error("ringing study", "a program with an upper dwell", "none");
  const std::vector<double> modes = translational_modal_frequencies(system);
  // The follower mode: the modal frequency nearest the section 5.5 closed form.
  const NaturalFrequencies closed = natural_frequencies(system);
  double follower_mode = modes.front();
  for (double w : modes) {
    if (std::abs(w - closed.follower_rad_per_s) < std::abs(follower_mode - closed.follower_rad_per_s)) follower_mode = w;
  }
  return {{"follower_rad_per_s", crossing_frequency(t, accel)},
          {"torsional_rad_per_s", crossing_frequency(t, speed)},
          {"follower_modal_rad_per_s", follower_mode},
          {"torsional_closed_form_rad_per_s", closed.torsional_rad_per_s},
          {"follower_closed_form_rad_per_s", closed.follower_rad_per_s},
          {"samples", t.size()}};
}

nlohmann::json jump_speed_study(const Case& c) {
  Case perfect = c;
  perfect.lift_error.mode = LiftErrorMode::none;
  const JumpOnset p = find_jump_onset(perfect);
  // With profile errors the onset is a random variable: its distribution
  // over realisations (seeds derived from the case's).
  Case errors = c;
  if (errors.lift_error.mode == LiftErrorMode::none) errors.lift_error.mode = LiftErrorMode::simulated;
  constexpr std::size_t kRealisations = 100;
  std::vector<double> onsets(kRealisations);
  std::vector<std::string> kinds(kRealisations);
  parallel_for(kRealisations, 0, [&](std::size_t i) {
    Case e = errors;
    e.lift_error.spec.seed = realisation_seed(errors.lift_error.spec.seed, i);
    const JumpOnset j = find_jump_onset(e);
    onsets[i] = j.found ? j.onset_rpm : std::nan("");
    kinds[i] = j.segment_kind;
  });
  std::size_t on_rise = 0;
  for (const std::string& k : kinds) on_rise += k == "rise";
  std::vector<double> sorted = onsets;
  std::sort(sorted.begin(), sorted.end());
  return {{"perfect", jump_onset_to_json(p)},
          {"with_error",
           {{"realisations", kRealisations},
            {"onset_rpm", {{"p2.5", percentile_sorted(sorted, 2.5)}, {"p50", percentile_sorted(sorted, 50.0)},
                           {"p97.5", percentile_sorted(sorted, 97.5)}}},
            {"fraction_first_on_rise", static_cast<double>(on_rise) / kRealisations}}}};
}

namespace {
OnceCache<SharedSimulation>& simulation_cache() {
  static OnceCache<SharedSimulation> cache;
  return cache;
}
OnceCache<std::vector<CriteriaSample>>& montecarlo_cache() {
  static OnceCache<std::vector<CriteriaSample>> cache;
  return cache;
}
}  // namespace

const SharedSimulation& shared_simulation(const Case& c) {
  return simulation_cache().get(case_to_json(c).dump(), [&] {
    const SimulationResult r = simulate_case(c);
    return SharedSimulation{simulation_to_json(r), r.criteria};
  });
}

const std::vector<CriteriaSample>& memoised_montecarlo(const Case& c, std::size_t samples, std::uint64_t seed) {
  const std::string key = case_to_json(c).dump() + "|" + std::to_string(samples) + "|" + std::to_string(seed);
  return montecarlo_cache().get(key, [&] {
    MonteCarloOptions o;
    o.samples = samples;
    o.seed = seed;
    return montecarlo_samples(c, o);
  });
}

SharedRunCounts shared_run_counts() {
  return {simulation_cache().made(), simulation_cache().requests(), montecarlo_cache().made(),
          montecarlo_cache().requests()};
}

nlohmann::json ratings_study(const Case& c, std::size_t samples) {
  // Per motion, the five criteria the thesis rates (Tables 6.4, 6.8, 6.11,
  // 6.14, 6.17): from one run for a perfect profile, from the medians of 100
  // realisations with lift error.
  struct Row {
    std::string motion;
    double rms, rise_max, rise_min, return_min, torque;
  };
  std::vector<Row> rows;
  for (std::string_view motion : thesis_motion_names()) {
    const Case m = with(c, {"program.motion=" + std::string(motion)});
    Row r{std::string(motion), 0, 0, 0, 0, 0};
    auto take = [](const Criteria& k) {
      return std::array<double, 5>{k.rms_deviation_m_per_s2, k.contact_force_rise_max_N.value_or(0.0),
                                   k.contact_force_rise_min_N.value_or(0.0), k.contact_force_return_min_N.value_or(0.0),
                                   k.cam_torque_rise_max_N_m.value_or(0.0)};
    };
    std::array<double, 5> v{};
    // A perfect profile or one measured table: one deterministic run.
    if (m.lift_error.mode == LiftErrorMode::none || m.lift_error.mode == LiftErrorMode::inspection) {
      v = take(shared_simulation(m).criteria);
    } else {
      const std::vector<CriteriaSample>& s = memoised_montecarlo(m, samples, m.lift_error.spec.seed);
      const char* names[] = {"rms_deviation_m_per_s2", "contact_force_N.rise_max", "contact_force_N.rise_min",
                             "contact_force_N.return_min", "cam_torque_N_m.rise_max"};
      for (std::size_t i = 0; i < 5; ++i) {
        std::vector<double> x = criterion_values(s, names[i]);
        std::sort(x.begin(), x.end());
        v[i] = percentile_sorted(x, 50.0);
      }
    }
    r.rms = v[0], r.rise_max = v[1], r.rise_min = v[2], r.return_min = v[3], r.torque = v[4];
    rows.push_back(r);
  }
  // Rank 1 (excellent) to 7 (bad): small vibration, force and torque are
  // good; a large minimum contact force (far from jump) is good.
  auto rank = [&](auto key, bool ascending) {
    std::vector<std::size_t> order(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return ascending ? key(rows[a]) < key(rows[b]) : key(rows[a]) > key(rows[b]);
    });
    std::vector<int> r(rows.size());
    for (std::size_t p = 0; p < order.size(); ++p) r[order[p]] = static_cast<int>(p + 1);
    return r;
  };
  const auto vib = rank([](const Row& r) { return r.rms; }, true);
  const auto pit = rank([](const Row& r) { return r.rise_max; }, true);
  const auto jr = rank([](const Row& r) { return r.rise_min; }, false);
  const auto jt = rank([](const Row& r) { return r.return_min; }, false);
  const auto tq = rank([](const Row& r) { return r.torque; }, true);
  nlohmann::json motions = nlohmann::json::object();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    motions[rows[i].motion] = {{"transient_vibration", vib[i]}, {"pitting_tendency", pit[i]}, {"jump_rise", jr[i]},
                               {"jump_return", jt[i]}, {"torque_requirement", tq[i]},
                               {"values", {{"rms_deviation_m_per_s2", rows[i].rms},
                                           {"rise_max_N", rows[i].rise_max},
                                           {"rise_min_N", rows[i].rise_min},
                                           {"return_min_N", rows[i].return_min},
                                           {"torque_rise_N_m", rows[i].torque}}}};
  }
  const bool one_run = c.lift_error.mode == LiftErrorMode::none || c.lift_error.mode == LiftErrorMode::inspection;
  return {{"motions", motions},
          {"basis", one_run ? "one run" : "medians of " + std::to_string(samples) + " realisations"}};
}

nlohmann::json surge_pairs_study(const Case& c, std::size_t samples) {
  // The same realisations (count and seed) run with the return-spring chain
  // and with IRS = 0; per criterion, the percentiles of the paired
  // differences (surge minus IRS = 0), which the realisation's own spread
  // does not blur.
  const std::uint64_t seed = c.lift_error.spec.seed;
  const std::vector<CriteriaSample>& a = memoised_montecarlo(with(c, {"spring.surge=true"}), samples, seed);
  const std::vector<CriteriaSample>& b = memoised_montecarlo(with(c, {"spring.surge=false"}), samples, seed);
  nlohmann::json out = nlohmann::json::object();
  for (const char* name : {"contact_force_N.rise_min", "contact_force_N.rise_max", "contact_force_N.upper_dwell_max",
                           "contact_force_N.return_max", "contact_force_N.return_min", "cam_torque_N_m.rise_max",
                           "cam_torque_N_m.return_min"}) {
    std::vector<double> d;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      const auto x = a[i].find(name), y = b[i].find(name);
      if (x != a[i].end() && y != b[i].end()) d.push_back(x->second - y->second);
    }
    std::sort(d.begin(), d.end());
    std::string pointer = std::string("/difference/") + name;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    out[nlohmann::json::json_pointer(pointer)] =
        d.empty() ? nlohmann::json(nullptr)
                  : nlohmann::json{{"p2.5", percentile_sorted(d, 2.5)},
                                   {"p50", percentile_sorted(d, 50.0)},
                                   {"p97.5", percentile_sorted(d, 97.5)},
                                   {"pairs", d.size()}};
  }
  out["realisations"] = samples;
  return out;
}

nlohmann::json run_study(const std::string& name, const Case& c, std::size_t samples, std::uint64_t seed) {
  if (name == "ratings") return ratings_study(c, samples);
  if (name == "jump_speed") return jump_speed_study(c);
  if (name == "precision") return precision_study();
  if (name == "liftoff") return liftoff_study();
  if (name == "solvers") return solvers_study(c);
  if (name == "convergence") return convergence_study(c);
  if (name == "step_table") return step_table_study(c);
  if (name == "ringing") return ringing_study(c);
  if (name == "surge_pairs") return surge_pairs_study(c, samples);
  if (name == "manufactured") return manufactured_study(c);
  if (name == "rigid_jump") return rigid_jump_study(c);
  if (name == "residual_vibration") return residual_vibration_study(c);
  if (name == "spring_modes") return spring_modes_study(c);
  if (name == "table_rounding") {
    TableRoundingOptions o;
    o.samples = samples;
    o.seed = seed;
    return table_rounding_study(c, o);
  }
  throw_input_error("study", "one of solvers convergence step_table ringing jump_speed precision ratings liftoff surge_pairs manufactured rigid_jump residual_vibration spring_modes table_rounding",
                    "'" + name + "'");
}

}  // namespace coscad
