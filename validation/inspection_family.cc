#include "validation/inspection_family.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string_view>

#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/case_values.h"
#include "reference/input_error.h"
#include "reference/motion/motion_law.h"
#include "validation/table_spec.h"
#include "validation/toml_strings.h"

namespace coscad {

namespace {

// As the joint suite's other families (validation/joint_suite.cc).
constexpr double kOutlierPercentile = 95.0;

std::string format_value(double x, const char* f = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

int printed_decimals(const std::string& text) {
  const auto dot = text.find('.');
  if (dot == std::string::npos) return 0;
  std::size_t end = dot + 1;
  while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
  return static_cast<int>(end - dot - 1);
}

double round_to(double x, int decimals) {
  if (!std::isfinite(x)) return x;
  const double scale = std::pow(10.0, decimals);
  return std::round(x * scale) / scale;
}

double number_at(const toml::table& t, const char* table, const char* key, const std::string& file) {
  if (auto v = t[table][key].value<double>()) return *v;
  throw_input_error(file + ": " + table + "." + key, "a number", "nothing");
}

// [estimate, low, high] of an [estimate] entry.
ParameterInterval interval_at(const toml::table& t, const char* key, const std::string& file) {
  const toml::array* a = t["estimate"][key].as_array();
  if (!a || a->size() != 3 || !(*a)[0].is_number() || !(*a)[1].is_number() || !(*a)[2].is_number()) {
    throw_input_error(file + ": estimate." + key, "[estimate, low, high]", "something else");
  }
  ParameterInterval p{(*a)[0].value<double>().value(), (*a)[1].value<double>().value(), (*a)[2].value<double>().value()};
  if (!(p.low <= p.estimate && p.estimate <= p.high && p.low > 0.0)) {
    throw_input_error(file + ": estimate." + key, "0 < low <= estimate <= high", format_value(p.low) + ", " +
                      format_value(p.estimate) + ", " + format_value(p.high));
  }
  return p;
}

std::vector<double> numbers_at(const toml::table& t, const char* key, const std::string& file) {
  std::vector<double> out;
  if (const toml::array* a = t["estimate"][key].as_array()) {
    for (const toml::node& n : *a) {
      if (auto v = n.value<double>()) out.push_back(*v);
    }
  }
  if (out.size() < 3 || !std::is_sorted(out.begin(), out.end())) {
    throw_input_error(file + ": estimate." + key, "at least 3 increasing numbers", std::to_string(out.size()) + " numbers");
  }
  return out;
}

// Ranks 1 (excellent) .. 7 (bad) of the seven motions, as `coscad study
// ratings` (validation/studies.cc: ratings_study) ranks them: small RMS,
// rise maximum force and rise torque are good, a large minimum force is
// good; ties keep the thesis order. A missing value ranks last.
std::array<int, 7> ranks(const std::array<double, 7>& v, bool ascending) {
  std::array<std::size_t, 7> order{0, 1, 2, 3, 4, 5, 6};
  auto key = [&](std::size_t i) {
    const double worst = ascending ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    return std::isnan(v[i]) ? worst : v[i];
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return ascending ? key(a) < key(b) : key(a) > key(b); });
  std::array<int, 7> r{};
  for (std::size_t p = 0; p < 7; ++p) r[order[p]] = static_cast<int>(p + 1);
  return r;
}

double criterion(const CriteriaSample& s, const std::string& name) {
  const auto it = s.find(name);
  return it == s.end() ? std::nan("") : it->second;
}

// The rating named `column` (Table 6.14's columns) of motion m in realisation r.
double rating(const std::vector<std::vector<CriteriaSample>>& runs, std::size_t r, std::size_t m, const std::string& name) {
  struct Rule {
    const char* rating;
    const char* criterion;
    bool ascending;
  };
  static const Rule rules[] = {{"transient_vibration", "rms_deviation_m_per_s2", true},
                               {"pitting_tendency", "contact_force_N.rise_max", true},
                               {"jump_rise", "contact_force_N.rise_min", false},
                               {"jump_return", "contact_force_N.return_min", false},
                               {"torque_requirement", "cam_torque_N_m.rise_max", true}};
  for (const Rule& rule : rules) {
    if (name != rule.rating) continue;
    std::array<double, 7> v{};
    for (std::size_t k = 0; k < 7; ++k) v[k] = criterion(runs[k][r], rule.criterion);
    return ranks(v, rule.ascending)[m];
  }
  throw_input_error("J.inspection rating", "one of transient_vibration pitting_tendency jump_rise jump_return torque_requirement",
                    "'" + name + "'");
}

double percentile_of(double x, const std::vector<double>& values) {
  double below = 0.0;
  for (double v : values) below += v < x ? 1.0 : v == x ? 0.5 : 0.0;
  return 100.0 * below / static_cast<double>(values.size());
}

}  // namespace

bool is_inspection_family(const std::filesystem::path& file) {
  const toml::table t = parse_spec_file(file.string());
  return t["model"].value_or(std::string()) == "inspection_like";
}

InspectionFamilySpec read_inspection_family(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table t = parse_spec_file(file);
  InspectionFamilySpec f;
  f.file = "joint/" + path.filename().string();
  f.id = required_text(t, "id", file);
  f.title = required_text(t, "title", file);
  f.why = required_text(t, "why", file);
  const std::int64_t samples = t["samples"].value_or(std::int64_t{200});
  if (samples < 2) throw_input_error(file + ": samples", "at least 2 realisations", std::to_string(samples));
  f.samples = static_cast<std::size_t>(samples);
  const std::int64_t seed = t["seed"].value_or(std::int64_t{1});
  if (seed < 0 || seed > (std::int64_t{1} << 40)) throw_input_error(file + ": seed", "an integer in [0, 2^40]", std::to_string(seed));
  f.seed = static_cast<std::uint64_t>(seed);
  const toml::table& ct = t;
  f.tables = toml_strings(ct["tables"]);
  f.settings = toml_strings(ct["set"]);
  if (f.tables.empty()) throw_input_error(file + ": tables", "a list of table spec files", "none");
  const std::string correlation = t["estimate"]["correlation"].value_or(std::string());
  f.model.correlation = key_values::value_of(key_values::error_correlation_names(), file + ": estimate.correlation", correlation);
  f.amplitude_m = interval_at(t, "amplitude_m", file);
  f.correlation_deg = interval_at(t, "correlation_deg", file);
  f.model.amplitude_m = f.amplitude_m.estimate;
  f.model.correlation_deg = f.correlation_deg.estimate;
  f.grid.correlation = f.model.correlation;
  f.grid.amplitude_m = numbers_at(t, "grid_amplitude_m", file);
  f.grid.correlation_deg = numbers_at(t, "grid_correlation_deg", file);
  f.grid.realisations = static_cast<std::size_t>(number_at(t, "estimate", "realisations", file));
  f.grid.seed = static_cast<std::uint64_t>(number_at(t, "estimate", "seed", file));
  if (const toml::array* figures = t["figure"].as_array()) {
    for (const toml::node& n : *figures) {
      const toml::table& g = *n.as_table();
      f.figures.push_back({required_text(g, "name", file), required_text(g, "title", file),
                           required_text(g, "kind", file), toml_strings(g["set"]), g["thesis"].value_or(std::string())});
    }
  }
  return f;
}

Case inspection_family_case(const InspectionFamilySpec& f) {
  Case c;
  for (const std::string& s : f.settings) apply_assignment(c, s);
  return c;
}

JointFamilyResult run_inspection_family(const InspectionFamilySpec& f, const std::filesystem::path& validation_dir,
                                        std::size_t samples, const std::function<void(const std::string&)>& progress) {
  JointFamilyResult out;
  out.id = f.id, out.title = f.title, out.spec_file = f.file, out.why = f.why;
  out.samples = samples ? samples : f.samples;
  out.seed = f.seed;
  out.cases = 7;
  if (progress) progress(f.id + ": 7 motions x " + std::to_string(out.samples) + " realisations");
  const std::vector<std::vector<CriteriaSample>> runs =
      inspection_like_runs(inspection_family_case(f), f.model, out.samples, f.seed);
  const auto motions = thesis_motion_names();
  std::vector<JointValue> values;
  std::vector<std::vector<double>> columns;  // per value, over realisations (rounded)
  std::vector<std::string> table_of;         // per value, its table's id
  for (const std::string& table_file : f.tables) {
    const TableSpec spec = read_spec(validation_dir / table_file);
    out.tables.push_back(spec.id);
    const Csv csv = read_csv(spec.table);
    const std::size_t row_col = column_index(spec, csv, "row");
    for (const std::vector<std::string>& row : csv.rows) {
      const auto mi = std::find(motions.begin(), motions.end(), row[row_col]);
      if (mi == motions.end()) throw_input_error(spec.table + ": row", "a thesis motion", "'" + row[row_col] + "'");
      const std::size_t m = static_cast<std::size_t>(mi - motions.begin());
      for (const ColumnCheck& check : spec.checks) {
        const std::string& text = row[column_index(spec, csv, check.column)];
        if (text.empty()) continue;
        JointValue v;
        v.id = spec.id + "." + row[row_col] + "." + check.column;
        v.reference = text;
        v.thesis = std::stod(text);
        v.decimals = printed_decimals(text);
        std::vector<double> x(out.samples);
        if (check.quantity.rfind("criteria.", 0) == 0) {
          v.quantity = check.quantity.substr(9);
          for (std::size_t r = 0; r < out.samples; ++r) x[r] = criterion(runs[m][r], v.quantity);
        } else if (check.quantity.rfind("motions.@ROW.", 0) == 0) {
          v.quantity = "rating." + check.quantity.substr(13);
          for (std::size_t r = 0; r < out.samples; ++r) x[r] = rating(runs, r, m, check.quantity.substr(13));
        } else {
          throw_input_error(spec.file + ": quantity", "criteria.NAME or motions.@ROW.RATING", "'" + check.quantity + "'");
        }
        for (double& y : x) y = round_to(y, v.decimals);
        values.push_back(std::move(v));
        columns.push_back(std::move(x));
        table_of.push_back(spec.id);
      }
    }
  }
  const JointScore scored = score_joint_family(std::move(values), columns, out);
  const std::vector<std::vector<double>>& realisations = scored.realisations;
  std::vector<double> thesis(out.values.size());
  for (std::size_t v = 0; v < out.values.size(); ++v) thesis[v] = out.values[v].thesis;

  // Which table carries the distance: each table's share of d_T, and the
  // percentile of the family without its last table (Table 6.14's ratings,
  // ranks of values that lie within a few per cent of each other).
  std::map<std::string, double> share;
  std::vector<std::size_t> kept;
  const std::string last = out.tables.back();
  for (std::size_t v = 0; v < out.values.size(); ++v) {
    const std::string& table = table_of[v];
    share[table] += out.values[v].deviation * out.values[v].deviation;
    if (table != last) kept.push_back(v);
  }
  std::string shares;
  for (const std::string& t : out.tables) shares += (shares.empty() ? "" : ", ") + t + " " + format_value(share[t], "%.2f");
  std::vector<double> thesis_kept;
  std::vector<std::vector<double>> kept_realisations(out.samples);
  for (std::size_t v : kept) {
    thesis_kept.push_back(thesis[v]);
    for (std::size_t r = 0; r < out.samples; ++r) kept_realisations[r].push_back(realisations[r][v]);
  }
  const JointDistances without_last = joint_distances(thesis_kept, kept_realisations);

  // Where the thesis's estimation statistics fall among these realisations:
  // at the estimate they must be ordinary, not in a tail.
  const std::array<double, 3> ts = summary_statistics(thesis_acceleration_table(validation_dir.parent_path().string()));
  std::vector<double> devn(out.samples), rms(out.samples);
  for (std::size_t r = 0; r < out.samples; ++r) {
    const std::array<double, 3> s = summary_statistics(acceleration_table(runs, r));
    devn[r] = s[0], rms[r] = s[1];
  }

  CheckResult& c = out.check;
  c.id = f.id + ".consistency";
  c.suite = "joint";
  c.quantity = "thesis_nearest_distance";
  std::string tables;
  for (const std::string& t : out.tables) tables += (tables.empty() ? "" : ", ") + t;
  c.provenance = "thesis " + tables + ": " + std::to_string(out.values.size()) +
                 " values, 7 motions, one measured cam; inspection-like error (" +
                 key_values::name_of(key_values::error_correlation_names(), f.model.correlation) + ") at A = " + format_interval(f.amplitude_m, "m") +
                 ", l = " + format_interval(f.correlation_deg, "deg");
  c.reference = "below p95";
  c.computed = "distance " + format_value(out.thesis_distance) + " at p" + format_value(out.percentile, "%.1f") +
               " of the leave-one-out distances (median " + format_value(out.median_distance) + ", p95 " +
               format_value(out.p95_distance) + ", n=" + std::to_string(out.samples) + "); best realisation " +
               std::to_string(out.best_index) + " (lift_error.seed " + std::to_string(out.best_seed) + "), " +
               std::to_string(out.within_10_percent) + " of " + std::to_string(out.values.size()) +
               " values within 10 %; A = " + format_interval(f.amplitude_m, "m") + ", l = " +
               format_interval(f.correlation_deg, "deg") + "; the thesis's DEVN at p" +
               format_value(percentile_of(ts[0], devn), "%.1f") + ", its mean ln RMS at p" +
               format_value(percentile_of(ts[1], rms), "%.1f") + "; distance by table: " + shares + "; without " + last +
               ": p" + format_value(without_last.percentile, "%.1f") + " (" + std::to_string(kept.size()) + " values)";
  c.percentile = out.percentile;
  c.tolerance.atol = kOutlierPercentile;
  c.tolerance.reason =
      "percentile below 95: the thesis's 105 values are one measured cam's, so at the parameters estimated from its "
      "Table 6.12 its distance to our nearest realisation must lie below the 95th percentile of our realisations' "
      "distances to their nearest other one";
  c.passed = out.percentile < kOutlierPercentile;
  const std::vector<std::string> model_settings = {
      "lift_error.amplitude_m=" + format_value(f.model.amplitude_m, "%.17g"),
      "lift_error.correlation_deg=" + format_value(f.model.correlation_deg, "%.17g")};
  for (const JointFigureRequest& g : f.figures) {
    JointFigureRequest r = g;
    r.settings.insert(r.settings.begin(), f.settings.begin(), f.settings.end());
    r.settings.insert(r.settings.end(), model_settings.begin(), model_settings.end());
    r.settings.push_back("lift_error.seed=" + std::to_string(out.best_seed));
    r.title += ", seed " + std::to_string(out.best_seed);
    out.figures.push_back(std::move(r));
  }
  return out;
}

}  // namespace coscad
