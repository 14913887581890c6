#include "validation/table_suite.h"

#include "engine/resources.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <optional>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/csv_file.h"
#include "engine/json_results.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "validation/run_cache.h"
#include "validation/studies.h"
#include "validation/table_spec.h"
#include "validation/toml_strings.h"
#include "engine/run.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

// The transcribed table through the project's one CSV reader
// (engine/csv_file.h): its first row is the header.
Csv read_csv_file(const std::string& path) {
  CsvTable t = parse_csv_table(read_text_file(path, "table"), path);
  Csv csv;
  csv.header = std::move(t.header);
  for (CsvRow& row : t.rows) csv.rows.push_back(std::move(row.fields));
  return csv;
}

std::string text(const toml::table& t, const char* key, const std::string& file) {
  return required_text(t, key, file);
}

Tolerance read_tolerance(const toml::table& t, const std::string& file, bool reason_required = true) {
  Tolerance tol;
  tol.rtol = t["rtol"].value_or(0.0);
  tol.atol = t["atol"].value_or(0.0);
  if (reason_required || t.contains("reason")) tol.reason = text(t, "reason", file);
  return tol;
}


TableSpec read_spec_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const toml::table t = parse_spec_file(file);
  TableSpec s;
  s.file = std::filesystem::path(file).filename().string();
  s.id = text(t, "id", file);
  s.title = text(t, "title", file);
  s.suite = text(t, "suite", file);
  s.command = text(t, "command", file);
  s.provenance = t["provenance"].value_or("thesis Table " + s.id.substr(1));
  s.not_reproducible = t["not_reproducible"].value_or(std::string());
  s.table = (path.parent_path() / text(t, "table", file)).lexically_normal().string();
  const toml::table& ct = t;
  s.settings = toml_strings(ct["set"]);
  s.samples = static_cast<std::size_t>(t["samples"].value_or(int64_t{0}));
  s.seed = static_cast<std::uint64_t>(t["seed"].value_or(int64_t{1}));
  if (s.command == "montecarlo" && s.samples < 2) {
    throw_input_error(file + ": samples", "at least 2 realisations for a montecarlo table", std::to_string(s.samples));
  }
  if (const toml::array* checks = t["check"].as_array()) {
    for (const toml::node& n : *checks) {
      const toml::table& c = *n.as_table();
      s.checks.push_back({text(c, "column", file), text(c, "quantity", file), read_tolerance(c, file),
                          c["provenance"].value_or(std::string()), c["kind"].value_or(std::string("value"))});
    }
  }
  if (const toml::array* ex = t["exception"].as_array()) {
    for (const toml::node& n : *ex) {
      const toml::table& c = *n.as_table();
      s.exceptions.push_back({toml_strings(c["rows"]), toml_strings(c["columns"]), read_tolerance(c, file, false),
                              c["explanation"].value_or(std::string())});
    }
  }
  return s;
}


struct CachedResult {
  nlohmann::json json;                  // theory / simulate JSON
  std::vector<CriteriaSample> samples;  // montecarlo realisations
};

// The results of the tables' rows, each made once however many rows (of
// however many tables, on however many threads) ask for it.
class ResultCache {
 public:
  explicit ResultCache(std::string data_dir) : data_dir_(std::move(data_dir)) {}

  static std::string key_of(const TableSpec& spec, const std::vector<std::string>& settings) {
    std::string key = spec.command + "|" + std::to_string(spec.samples) + "|" + std::to_string(spec.seed);
    for (const std::string& s : settings) key += "|" + s;
    return key;
  }

  const CachedResult& get(const TableSpec& spec, const std::vector<std::string>& settings) {
    return cache_.get(key_of(spec, settings), [&] { return make(spec, settings); });
  }

 private:
  CachedResult make(const TableSpec& spec, const std::vector<std::string>& settings) const {
    Case c;
    // "${data}" in a setting is the data folder (for the paths of files).
    for (std::string s : settings) {
      if (const auto at = s.find("${data}"); at != std::string::npos) s.replace(at, 7, data_dir_);
      apply_assignment(c, s);
    }
    CachedResult r;
    if (spec.command == "theory") {
      r.json = theory_to_json(theory_case(c));
    } else if (spec.command == "simulate") {
      r.json = shared_simulation(c).json;
    } else if (spec.command.rfind("study:", 0) == 0) {
      r.json = run_study(spec.command.substr(6), c, spec.samples ? spec.samples : 100);
    } else if (spec.command == "montecarlo") {
      r.samples = memoised_montecarlo(c, spec.samples, spec.seed);
    } else {
      throw_input_error(spec.id + ": command", "theory, simulate, montecarlo or study:NAME", "'" + spec.command + "'");
    }
    return r;
  }

  OnceCache<CachedResult> cache_;
  std::string data_dir_;
};

std::string format_value(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// A thesis value against one computed value (theory, simulate, studies).
void compare_with_value(const nlohmann::json& result, const std::string& ref_text, const TableSpec& spec,
                        const std::string& kind, CheckResult& c) {
  const nlohmann::json* value = json_at(result, c.quantity);
  if (value && kind == "in_band") {
    // Keys with a dot: looked up directly, not as a dotted path.
    const nlohmann::json* lo = value->contains("p2.5") ? &(*value)["p2.5"] : nullptr;
    const nlohmann::json* hi = value->contains("p97.5") ? &(*value)["p97.5"] : nullptr;
    const double ref = std::stod(ref_text);
    if (lo && hi && lo->is_number() && hi->is_number()) {
      c.computed = "[" + format_value(lo->get<double>()) + ", " + format_value(hi->get<double>()) + "]";
      c.passed = ref >= lo->get<double>() && ref <= hi->get<double>();
    } else {
      c.computed = "missing";
    }
    return;
  }
  if (value && kind == "just_above" && value->is_number()) {
    const double x = value->get<double>();
    const double ref = std::stod(ref_text);
    c.computed = format_value(x);
    c.relative_deviation = (x - ref) / std::abs(ref);
    c.passed = x > ref && x <= ref + std::max(c.tolerance.atol, c.tolerance.rtol * std::abs(ref));
    return;
  }
  if (!value) {
    c.computed = "missing";
  } else if (value->is_boolean()) {
    c.computed = value->get<bool>() ? "true" : "false";
    if (ref_text[0] == '@') {
      const nlohmann::json* r = json_at(result, ref_text.substr(1));
      c.reference = r && r->is_boolean() ? (r->get<bool>() ? "true" : "false") : "missing";
      c.provenance += " (" + ref_text.substr(1) + ")";
    }
    c.passed = c.computed == c.reference;
  } else if (value->is_number()) {
    const double x = value->get<double>();
    // "@name": the reference is another quantity of the same result (a
    // closed form checked against an independent computation).
    double ref = 0.0;
    if (ref_text[0] == '@') {
      const nlohmann::json* r = json_at(result, ref_text.substr(1));
      if (!r || !r->is_number()) {
        throw_input_error(spec.table, "a reference quantity '" + ref_text.substr(1) + "' in the result",
                          "no such number");
      }
      ref = r->get<double>();
      c.reference = format_value(ref);
      c.provenance += " (" + ref_text.substr(1) + ")";
    } else {
      ref = std::stod(ref_text);
    }
    c.computed = format_value(x);
    if (ref != 0.0) c.relative_deviation = (x - ref) / std::abs(ref);
    c.passed = within(x, ref, c.tolerance);
  } else {
    c.computed = value->dump();
  }
}

// A thesis value (one random draw) against the distribution over realisations.
void compare_with_realisations(const std::string& kind, const std::vector<CriteriaSample>& samples,
                               const std::string& ref_text, CheckResult& c) {
  const std::string name = c.quantity.rfind("criteria.", 0) == 0 ? c.quantity.substr(9) : c.quantity;
  std::vector<double> v = criterion_values(samples, name);
  if (v.empty()) {
    c.computed = "missing";
    return;
  }
  std::sort(v.begin(), v.end());
  const double ref = std::stod(ref_text);
  const double lo = percentile_sorted(v, 2.5), median = percentile_sorted(v, 50.0), hi = percentile_sorted(v, 97.5);
  // Percentile rank of the thesis value, ties counted half.
  const auto below = std::lower_bound(v.begin(), v.end(), ref) - v.begin();
  const auto not_above = std::upper_bound(v.begin(), v.end(), ref) - v.begin();
  const double rank = 100.0 * (0.5 * static_cast<double>(below + not_above)) / static_cast<double>(v.size());
  c.percentile = rank;
  c.median = median;
  if (kind == "median") {
    c.computed = "p50 " + format_value(median);
    c.relative_deviation = (median - ref) / std::abs(ref);
    c.passed = within(median, ref, c.tolerance);
  } else {
    char text[160];
    std::snprintf(text, sizeof text, "at p%.1f of [%s, %s] (p50 %s, n=%zu)", rank, format_value(lo).c_str(),
                  format_value(hi).c_str(), format_value(median).c_str(), v.size());
    c.computed = text;
    c.band_low = lo;
    c.band_high = hi;
    c.passed = ref >= lo && ref <= hi;
  }
}

void run_table(const TableSpec& spec, ResultCache& cache, TableResult& out) {
  const Csv csv = read_csv_file(spec.table);
  const std::size_t row_col = column_index(spec, csv, "row");
  const std::size_t label_col = column_index(spec, csv, "label");
  std::vector<std::size_t> matched(spec.exceptions.size(), 0), needed(spec.exceptions.size(), 0);
  for (const std::vector<std::string>& row : csv.rows) {
    const std::vector<std::string> settings = row_settings(spec, csv, row);
    const CachedResult& cached = cache.get(spec, settings);
    for (const ColumnCheck& check : spec.checks) {
      const std::string& ref_text = row[column_index(spec, csv, check.column)];
      if (ref_text.empty()) continue;  // the thesis gives no value here
      CheckResult c;
      c.id = spec.id + "." + row[row_col] + "." + check.column;
      c.suite = spec.suite;
      // "@ROW" in a quantity stands for the row's id (one result holding
      // every row, as the ratings study's).
      c.quantity = check.quantity;
      if (const auto at = c.quantity.find("@ROW"); at != std::string::npos) c.quantity.replace(at, 4, row[row_col]);
      c.provenance = (check.provenance.empty() ? spec.provenance : check.provenance) + ", row " + row[label_col] +
                     ", column " + check.column;
      c.reference = ref_text;
      c.tolerance = check.tolerance;
      std::string explanation;
      std::optional<std::size_t> explaining;  // the exception whose explanation applies
      for (std::size_t k = 0; k < spec.exceptions.size(); ++k) {
        const Exception& e = spec.exceptions[k];
        const bool row_match = std::find(e.rows.begin(), e.rows.end(), row[row_col]) != e.rows.end();
        const bool col_match = e.columns.empty() ||
                               std::find(e.columns.begin(), e.columns.end(), check.column) != e.columns.end();
        if (!row_match || !col_match) continue;
        ++matched[k];
        if (!e.tolerance.reason.empty()) {
          c.tolerance = e.tolerance;
          ++needed[k];  // a tolerance of its own is in use wherever it matches
        }
        if (!e.explanation.empty()) {
          explanation = e.explanation;
          explaining = k;
        }
      }
      if (spec.command == "montecarlo") {
        compare_with_realisations(check.kind, cached.samples, ref_text, c);
      } else {
        compare_with_value(cached.json, ref_text, spec, check.kind, c);
      }
      if (!spec.not_reproducible.empty()) {  // shown, never counted as a pass
        c.passed = false;
        explanation = spec.not_reproducible;
      }
      // A spec may explain a thesis value it does not reproduce; the check
      // then counts as neither passed nor failed, and the report says why.
      if (!c.passed && !explanation.empty()) {
        c.explained = true;
        c.explanation = explanation;
        if (explaining) ++needed[*explaining];
      }
      out.checks.push_back(std::move(c));
    }
  }
  for (std::size_t k = 0; k < spec.exceptions.size(); ++k) {
    if (needed[k] > 0 || !spec.not_reproducible.empty()) continue;
    const Exception& e = spec.exceptions[k];
    CheckResult c;
    c.id = spec.id + ".exception." + std::to_string(k + 1);
    c.suite = spec.suite;
    c.quantity = "exception";
    c.provenance = spec.file + ", exception " + std::to_string(k + 1);
    c.reference = "in use";
    c.computed = matched[k] == 0 ? "matches no value" : "stale: all " + std::to_string(matched[k]) + " values pass";
    c.explanation = matched[k] == 0 ? "no row and column of the table match this exception: check its names"
                                    : "every value this exception explains now passes: remove it (\"" +
                                          e.explanation.substr(0, 80) + "...\")";
    c.passed = false;
    out.checks.push_back(std::move(c));
  }
}

}  // namespace

TableSpec read_spec(const std::filesystem::path& path) { return read_spec_file(path); }
Csv read_csv(const std::string& path) { return read_csv_file(path); }

std::vector<std::string> row_settings(const TableSpec& spec, const Csv& csv, const std::vector<std::string>& row) {
  std::vector<std::string> settings = spec.settings;
  for (std::size_t i = 0; i < csv.header.size(); ++i) {
    if (csv.header[i].rfind("set:", 0) == 0) settings.push_back(csv.header[i].substr(4) + "=" + row[i]);
  }
  return settings;
}

std::size_t column_index(const TableSpec& spec, const Csv& csv, const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  if (it == csv.header.end()) throw_input_error(spec.table, "a column named '" + name + "'", "no such column");
  return static_cast<std::size_t>(it - csv.header.begin());
}

std::string default_data_dir() { return data_dir(); }

std::vector<TableResult> run_table_suites(const std::string& data_dir,
                                          const std::vector<std::string>& suites,
                                          const std::function<void(const std::string&)>& progress) {
  const std::filesystem::path dir = std::filesystem::path(data_dir) / "validation";
  if (!std::filesystem::is_directory(dir)) {
    throw_input_error("--data", "a folder holding validation/*.toml", "'" + data_dir + "'");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  // Numeric order: Table 6.2 before Table 6.10 in the rows and the report.
  std::sort(files.begin(), files.end(), [](const std::filesystem::path& a, const std::filesystem::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  std::vector<TableSpec> specs;
  std::vector<std::string> known;
  for (const auto& file : files) {
    specs.push_back(read_spec_file(file));
    if (std::find(known.begin(), known.end(), specs.back().suite) == known.end()) {
      known.push_back(specs.back().suite);
    }
  }
  // The joint suite (validation/joint_suite.h) is run by its own function;
  // it is named here so that an unknown suite's message lists it.
  if (std::filesystem::is_directory(dir / "joint")) known.push_back("joint");
  std::sort(known.begin(), known.end());
  for (const std::string& s : suites) {
    if (std::find(known.begin(), known.end(), s) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw_input_error("--suite", "one of " + list, "'" + s + "'");
    }
  }
  std::vector<std::size_t> selected;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (suites.empty() || std::find(suites.begin(), suites.end(), specs[i].suite) != suites.end()) selected.push_back(i);
  }
  // Every distinct run the selected tables' rows read, in table and row
  // order, made on all cores (engine/parallel.h); the tables are then
  // compared in their order from the results, so the output is the same
  // for any thread count. A run belongs to the first table that reads it.
  struct Run {
    std::size_t table;  // index into `selected`
    std::vector<std::string> settings;
    double seconds = 0.0;
    std::exception_ptr error;
  };
  std::vector<Run> runs;
  {
    std::set<std::string> keys;
    for (std::size_t t = 0; t < selected.size(); ++t) {
      const TableSpec& spec = specs[selected[t]];
      const Csv csv = read_csv_file(spec.table);
      for (const std::vector<std::string>& row : csv.rows) {
        std::vector<std::string> settings = row_settings(spec, csv, row);
        if (keys.insert(ResultCache::key_of(spec, settings)).second) runs.push_back({t, std::move(settings), 0.0, {}});
      }
    }
  }
  ResultCache cache(data_dir);
  std::mutex progress_mutex;
  std::vector<bool> started(selected.size(), false);
  parallel_for(runs.size(), 0, [&](std::size_t k) {
    Run& run = runs[k];
    const TableSpec& spec = specs[selected[run.table]];
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!started[run.table]) progress(spec.id + " " + spec.title);
      started[run.table] = true;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      cache.get(spec, run.settings);
    } catch (const Cancelled&) {
      throw;
    } catch (...) {
      // Kept for its place in the order: the first table's error is the
      // one reported, whichever thread met it first.
      run.error = std::current_exception();
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  // Every table is told once: one whose runs another table made first (or
  // that has no rows) is told now, before the comparisons.
  if (progress) {
    for (std::size_t t = 0; t < selected.size(); ++t) {
      if (!started[t]) progress(specs[selected[t]].id + " " + specs[selected[t]].title);
    }
  }
  std::vector<double> seconds(selected.size(), 0.0);
  for (const Run& run : runs) {
    if (run.error) std::rethrow_exception(run.error);
    seconds[run.table] += run.seconds;
  }
  std::vector<TableResult> results;
  for (std::size_t t = 0; t < selected.size(); ++t) {
    const TableSpec& spec = specs[selected[t]];
    TableResult r{spec.id, spec.title, spec.suite, files[selected[t]].filename().string(), {}};
    const auto start = std::chrono::steady_clock::now();
    run_table(spec, cache, r);
    r.seconds = seconds[t] + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace coscad
