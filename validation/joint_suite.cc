#include "validation/joint_suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/montecarlo.h"
#include "reference/input_error.h"
#include "validation/inspection_family.h"
#include "validation/table_spec.h"
#include "validation/toml_strings.h"

#include <nlohmann/json.hpp>

namespace coscad {
namespace {

// The consistency check's threshold: the thesis is an outlier of our
// distribution when its distance is at or above the 95th percentile of the
// realisations' own leave-one-out distances (a one-sided 5 % test).
constexpr double kOutlierPercentile = 95.0;

struct FamilySpec {
  std::string file, id, title, why;
  std::size_t samples = 200;
  std::uint64_t seed = 1;
  std::vector<std::string> tables;
  std::vector<JointFigureRequest> figures;
};

FamilySpec read_family(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table t = parse_spec_file(file);
  FamilySpec f;
  f.file = "joint/" + path.filename().string();
  f.id = required_text(t, "id", file);
  f.title = required_text(t, "title", file);
  f.why = required_text(t, "why", file);
  const std::int64_t samples = t["samples"].value_or(std::int64_t{200});
  if (samples < 2) throw_input_error(file + ": samples", "at least 2 realisations", std::to_string(samples));
  f.samples = static_cast<std::size_t>(samples);
  const std::int64_t seed = t["seed"].value_or(std::int64_t{1});
  // Realisation i runs with lift_error.seed = seed + i, a case key: exact
  // in a double, as every case value is.
  constexpr std::int64_t kLargestSeed = std::int64_t{1} << 53;
  if (seed < 0 || seed > kLargestSeed - samples) {
    throw_input_error(file + ": seed", "an integer in [0, " + std::to_string(kLargestSeed - samples) + "]",
                      std::to_string(seed));
  }
  f.seed = static_cast<std::uint64_t>(seed);
  const toml::table& ct = t;
  f.tables = toml_strings(ct["tables"]);
  if (f.tables.empty()) throw_input_error(file + ": tables", "a list of statistical spec files", "none");
  if (const toml::array* figures = t["figure"].as_array()) {
    for (const toml::node& n : *figures) {
      const toml::table& g = *n.as_table();
      f.figures.push_back({required_text(g, "name", file), required_text(g, "title", file),
                           required_text(g, "kind", file), toml_strings(g["set"]),
                           g["thesis"].value_or(std::string())});
    }
  }
  return f;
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

std::string format_value(double x, const char* f = "%.4g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// A family's value before the run: which case, which criterion.
struct Pending {
  JointValue value;
  std::size_t case_index = 0;
};

}  // namespace

double capped_relative_deviation(double x, double ref) {
  if (std::isnan(x)) return 1.0;
  if (x == ref) return 0.0;
  const double sign = x > ref ? 1.0 : -1.0;
  if (ref == 0.0) return sign;
  return sign * std::min(std::abs(x - ref) / std::abs(ref), 1.0);
}

double joint_distance(const std::vector<double>& values, const std::vector<double>& reference) {
  double d = 0.0;
  for (std::size_t v = 0; v < reference.size(); ++v) {
    const double e = capped_relative_deviation(values[v], reference[v]);
    d += e * e;
  }
  return d;
}

JointDistances joint_distances(const std::vector<double>& thesis, const std::vector<std::vector<double>>& realisations) {
  const std::size_t n = realisations.size();
  if (n < 2) throw_input_error("joint suite", "at least 2 realisations", std::to_string(n));
  JointDistances out;
  out.thesis_distance = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < n; ++r) {
    const double d = joint_distance(realisations[r], thesis);
    if (d < out.thesis_distance) out.thesis_distance = d, out.nearest = r;
  }
  out.leave_one_out.assign(n, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t r = 0; r < n; ++r) {
      if (r != j) out.leave_one_out[j] = std::min(out.leave_one_out[j], joint_distance(realisations[r], realisations[j]));
    }
  }
  double below = 0.0;
  for (double d : out.leave_one_out) below += d < out.thesis_distance ? 1.0 : d == out.thesis_distance ? 0.5 : 0.0;
  out.percentile = 100.0 * below / static_cast<double>(n);
  return out;
}

JointScore score_joint_family(std::vector<JointValue> values, const std::vector<std::vector<double>>& columns,
                              JointFamilyResult& out) {
  std::vector<double> thesis(values.size());
  std::vector<std::vector<double>> realisations(out.samples, std::vector<double>(values.size()));
  for (std::size_t v = 0; v < values.size(); ++v) {
    thesis[v] = values[v].thesis;
    for (std::size_t r = 0; r < out.samples; ++r) realisations[r][v] = columns[v][r];
  }
  const JointDistances d = joint_distances(thesis, realisations);
  out.best_index = d.nearest;
  out.best_seed = out.seed + d.nearest;
  out.thesis_distance = d.thesis_distance;
  out.percentile = d.percentile;
  std::vector<double> sorted = d.leave_one_out;
  std::sort(sorted.begin(), sorted.end());
  out.median_distance = percentile_sorted(sorted, 50.0);
  out.p95_distance = percentile_sorted(sorted, kOutlierPercentile);
  for (std::size_t v = 0; v < values.size(); ++v) {
    values[v].best = realisations[d.nearest][v];
    values[v].deviation = capped_relative_deviation(values[v].best, values[v].thesis);
    if (std::abs(values[v].deviation) <= 0.10) ++out.within_10_percent;
  }
  out.values = std::move(values);
  return {d, std::move(realisations)};
}


namespace {

JointFamilyResult run_family(const FamilySpec& f, const std::filesystem::path& validation_dir, std::size_t samples,
                             const std::function<void(const std::string&)>& progress) {
  JointFamilyResult out;
  out.id = f.id, out.title = f.title, out.spec_file = f.file, out.why = f.why;
  out.samples = samples ? samples : f.samples;
  out.seed = f.seed;
  if (f.seed + out.samples - 1 > (std::uint64_t{1} << 53)) {
    throw_input_error("--samples", "at most " + std::to_string((std::uint64_t{1} << 53) - f.seed + 1) +
                      " realisations from seed " + std::to_string(f.seed), std::to_string(out.samples));
  }
  std::vector<Case> cases;
  std::map<std::string, std::size_t> case_of_key;
  std::vector<Pending> pending;
  for (const std::string& table_file : f.tables) {
    const TableSpec spec = read_spec(validation_dir / table_file);
    if (spec.command != "montecarlo") {
      throw_input_error(f.file + ": tables", "specs with command montecarlo", "'" + table_file + "' (" + spec.command + ")");
    }
    out.tables.push_back(spec.id);
    const Csv csv = read_csv(spec.table);
    const std::size_t row_col = column_index(spec, csv, "row");
    for (const std::vector<std::string>& row : csv.rows) {
      Case c;
      for (const std::string& s : row_settings(spec, csv, row)) apply_assignment(c, s);
      const std::string key = case_to_json(c).dump();
      auto [it, fresh] = case_of_key.emplace(key, cases.size());
      if (fresh) cases.push_back(c);
      for (const ColumnCheck& check : spec.checks) {
        if (check.kind != "band" && check.kind != "median") continue;
        const std::string& text = row[column_index(spec, csv, check.column)];
        if (text.empty()) continue;
        Pending p;
        p.value.id = spec.id + "." + row[row_col] + "." + check.column;
        p.value.quantity = check.quantity.rfind("criteria.", 0) == 0 ? check.quantity.substr(9) : check.quantity;
        p.value.reference = text;
        p.value.thesis = std::stod(text);
        p.value.decimals = printed_decimals(text);
        p.case_index = it->second;
        pending.push_back(std::move(p));
      }
    }
  }
  out.cases = cases.size();
  // Every case over the same realisations: realisation i of every case
  // draws its lift error from lift_error.seed = seed + i.
  std::vector<std::vector<CriteriaSample>> runs(cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k) {
    if (progress) progress(f.id + ": case " + std::to_string(k + 1) + " of " + std::to_string(cases.size()));
    MonteCarloOptions o;
    o.samples = out.samples;
    o.seed = f.seed;
    o.consecutive_seeds = true;
    runs[k] = montecarlo_samples(cases[k], o);
  }
  // Values; a number printed again for the same run (the basic row repeats
  // in most tables) counts once.
  std::vector<JointValue> values;
  std::vector<std::vector<double>> columns;  // per value, over realisations (rounded)
  std::map<std::string, std::size_t> seen;
  for (Pending& p : pending) {
    std::vector<double> raw(out.samples);
    for (std::size_t r = 0; r < out.samples; ++r) {
      const auto it = runs[p.case_index][r].find(p.value.quantity);
      raw[r] = it == runs[p.case_index][r].end() ? std::nan("") : it->second;
    }
    std::string key = p.value.quantity + "|" + format_value(p.value.thesis, "%.17g") + "|";
    key.append(reinterpret_cast<const char*>(raw.data()), raw.size() * sizeof(double));
    if (auto s = seen.find(key); s != seen.end()) {
      JointValue& first = values[s->second];
      first.also += (first.also.empty() ? "" : ", ") + p.value.id;
      continue;
    }
    seen.emplace(key, values.size());
    for (double& x : raw) x = round_to(x, p.value.decimals);
    values.push_back(std::move(p.value));
    columns.push_back(std::move(raw));
  }
  score_joint_family(std::move(values), columns, out);

  CheckResult& c = out.check;
  c.id = f.id + ".consistency";
  c.suite = "joint";
  c.quantity = "thesis_nearest_distance";
  std::string tables;
  for (const std::string& t : out.tables) tables += (tables.empty() ? "" : ", ") + t;
  c.provenance = "thesis " + tables + ": " + std::to_string(out.values.size()) + " distinct values, " +
                 std::to_string(out.cases) + " cases, one realisation";
  c.reference = "below p95";
  c.computed = "distance " + format_value(out.thesis_distance) + " at p" + format_value(out.percentile, "%.1f") +
               " of the leave-one-out distances (median " + format_value(out.median_distance) + ", p95 " +
               format_value(out.p95_distance) + ", n=" + std::to_string(out.samples) + "); best realisation " +
               std::to_string(out.best_index) + " (lift_error.seed " + std::to_string(out.best_seed) + "), " +
               std::to_string(out.within_10_percent) + " of " + std::to_string(out.values.size()) +
               " values within 10 %";
  c.percentile = out.percentile;
  c.tolerance.atol = kOutlierPercentile;  // shown as the tolerance: the percentile bound
  c.tolerance.reason =
      "percentile below 95: the thesis's values are one realisation of the lift error, so its distance to our "
      "nearest realisation must lie below the 95th percentile of our realisations' distances to their nearest "
      "other one";
  c.passed = out.percentile < kOutlierPercentile;
  for (const JointFigureRequest& g : f.figures) {
    JointFigureRequest r = g;
    r.settings.push_back("lift_error.seed=" + std::to_string(out.best_seed));
    r.title += ", seed " + std::to_string(out.best_seed);
    out.figures.push_back(std::move(r));
  }
  return out;
}

}  // namespace

std::vector<JointFamilyResult> run_joint_suite(const std::string& data_dir, std::size_t samples,
                                               const std::function<void(const std::string&)>& progress) {
  const std::filesystem::path validation_dir = std::filesystem::path(data_dir) / "validation";
  const std::filesystem::path dir = validation_dir / "joint";
  if (!std::filesystem::is_directory(dir)) {
    throw_input_error("--suite joint", "a folder holding validation/joint/*.toml", "'" + dir.string() + "'");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  std::vector<JointFamilyResult> out;
  for (const auto& file : files) {
    const auto start = std::chrono::steady_clock::now();
    out.push_back(is_inspection_family(file)
                      ? run_inspection_family(read_inspection_family(file), validation_dir, samples, progress)
                      : run_family(read_family(file), validation_dir, samples, progress));
    out.back().seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

nlohmann::json joint_to_json(const std::vector<JointFamilyResult>& families) {
  nlohmann::json a = nlohmann::json::array();
  for (const JointFamilyResult& f : families) {
    nlohmann::json values = nlohmann::json::array();
    for (const JointValue& v : f.values) {
      nlohmann::json j{{"id", v.id}, {"quantity", v.quantity}, {"thesis", v.thesis}, {"deviation", v.deviation}};
      j["best"] = std::isfinite(v.best) ? nlohmann::json(v.best) : nlohmann::json(nullptr);
      if (!v.also.empty()) j["also"] = v.also;
      values.push_back(j);
    }
    a.push_back({{"id", f.id},
                 {"tables", f.tables},
                 {"samples", f.samples},
                 {"seed", f.seed},
                 {"cases", f.cases},
                 {"thesis_distance", f.thesis_distance},
                 {"leave_one_out_median", f.median_distance},
                 {"leave_one_out_p95", f.p95_distance},
                 {"percentile", f.percentile},
                 {"passed", f.check.passed},
                 {"best_index", f.best_index},
                 {"best_seed", f.best_seed},
                 {"within_10_percent", f.within_10_percent},
                 {"values", values}});
  }
  return a;
}

}  // namespace coscad
