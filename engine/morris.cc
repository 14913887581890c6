#include "engine/morris.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/distributed.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/input_error.h"
#include "reports/printf_string.h"

namespace coscad {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool is_numeric_key(const Case& c, const std::string& key) {
  for (const auto& [k, v] : resolved_case_values(c)) {
    if (k == key) return std::holds_alternative<double>(v) && !is_integer_key(key);
  }
  return false;
}

bool known_key(const Case& c, const std::string& key) {
  for (const auto& [k, v] : resolved_case_values(c)) {
    if (k == key) return true;
  }
  return false;
}

double parse_number(const std::string& text, const std::string& where, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) throw_input_error(where, what + ": a finite number", "'" + text + "'");
  return v;
}

// Trajectory t's generator: seeded from (seed, t) only.
std::mt19937_64 generator(std::uint64_t seed, std::size_t t) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                  static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(static_cast<std::uint64_t>(t) >> 32)};
  return std::mt19937_64(s);
}

// An integer in [0, n) from the generator's bits (the same on every
// standard library, unlike std::uniform_int_distribution).
std::size_t draw(std::mt19937_64& g, std::size_t n) { return static_cast<std::size_t>(g() % n); }


}  // namespace

std::vector<KeyRange> parse_ranges(const std::string& body, const std::string& source) {
  const Case probe;
  std::vector<KeyRange> out;
  std::istringstream in(body);
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    const std::string t = trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(t);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(trim(cell));
    if (cells.size() != 3) throw_input_error(where, "three cells: key,low,high", "'" + t + "'");
    if (out.empty() && cells[0] == "key" && cells[1] == "low" && cells[2] == "high") continue;
    KeyRange r{cells[0], 0.0, 0.0};
    if (!known_key(probe, r.key)) throw_input_error(where, "a case key of `coscad keys`", "'" + r.key + "'");
    if (!is_numeric_key(probe, r.key)) throw_input_error(where + ": " + r.key, "a numeric key", "a key of another type");
    r.low = parse_number(cells[1], where, "low");
    r.high = parse_number(cells[2], where, "high");
    if (!(r.low < r.high)) throw_input_error(where + ": " + r.key, "low < high", cells[1] + " >= " + cells[2]);
    for (double v : {r.low, r.high}) {
      Case c = probe;
      apply_case_value(c, r.key, CaseValue(v), where);  // the key's own range and unit
    }
    for (const KeyRange& e : out) {
      if (e.key == r.key) throw_input_error(where, "each key once", "'" + r.key + "' again");
    }
    out.push_back(r);
  }
  if (out.empty()) throw_input_error(source, "at least one line key,low,high", "none");
  return out;
}

std::vector<KeyRange> read_ranges_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_input_error("--ranges", "a readable ranges file (key,low,high per line)", "'" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return parse_ranges(s.str(), path);
}

MorrisResult morris_screening(const Case& base, const MorrisOptions& o) {
  if (o.ranges.empty()) throw_input_error("--ranges", "at least one key range", "none");
  if (o.levels < 2 || o.levels % 2 != 0 || o.levels > 100) {
    throw_input_error("--levels", "an even number of grid levels in [2, 100]", std::to_string(o.levels));
  }
  if (o.trajectories < 2 || o.trajectories > 100000) {
    throw_input_error("--trajectories", "a number of trajectories in [2, 100000]", std::to_string(o.trajectories));
  }
  check_case(base);
  const std::size_t k = o.ranges.size(), p = o.levels;
  const double delta = static_cast<double>(p) / (2.0 * (p - 1.0));
  MorrisResult out;
  out.ranges = o.ranges, out.trajectories = o.trajectories, out.levels = p, out.seed = o.seed;
  // The design: per trajectory k + 1 points, and which key each step moves.
  std::vector<std::size_t> moved;  // per step (trajectory-major), the key
  std::vector<double> sign;
  for (std::size_t t = 0; t < o.trajectories; ++t) {
    std::mt19937_64 g = generator(o.seed, t);
    std::vector<double> u(k);
    // Start levels 0 .. p/2 - 1 of 1/(p - 1): every move of Delta stays inside.
    for (double& v : u) v = static_cast<double>(draw(g, p / 2)) / (p - 1.0);
    // Half the keys start high and move down (the direction at random).
    for (double& v : u) {
      if (draw(g, 2) == 1) v += delta;
    }
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = k; i > 1; --i) std::swap(order[i - 1], order[draw(g, i)]);  // Fisher-Yates
    out.points.push_back(u);
    for (std::size_t j : order) {
      const double s = u[j] + delta <= 1.0 + 1e-12 ? 1.0 : -1.0;
      u[j] += s * delta;
      out.points.push_back(u);
      moved.push_back(j), sign.push_back(s);
    }
  }
  const std::size_t n = out.points.size();
  std::vector<Case> cases(n, base);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      const KeyRange& r = o.ranges[j];
      apply_case_value(cases[i], r.key, CaseValue(r.low + out.points[i][j] * (r.high - r.low)), "--ranges");
    }
    check_case(cases[i]);
  }
  // Runs spread over ranks (item i on rank i mod size) and threads, each
  // slot its own; gathered in index order.
  const Distribution d = distribution();
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(d.rank); i < n; i += static_cast<std::size_t>(d.size)) mine.push_back(i);
  std::vector<std::string> encoded(mine.size());
  parallel_for(mine.size(), o.threads, [&](std::size_t m) {
    encoded[m] = nlohmann::json(criteria_by_name(simulate_case(cases[mine[m]]).criteria)).dump();
  });
  std::vector<CriteriaSample> samples;
  for (const std::string& t : gather_in_index_order(encoded, n)) samples.push_back(nlohmann::json::parse(t).get<CriteriaSample>());
  if (o.criteria.empty()) {
    for (const auto& [name, v] : samples.front()) {
      if (name.rfind("jump.", 0) == 0 || name.find("_cam_angle_deg.") != std::string::npos) continue;
      out.criteria.push_back(name);
    }
  } else {
    for (const std::string& name : o.criteria) criterion_value(samples.front(), name);  // throws, naming them
    out.criteria = o.criteria;
  }
  for (const CriteriaSample& s : samples) {
    std::vector<double> row;
    for (const std::string& name : out.criteria) row.push_back(criterion_value(s, name));
    out.values.push_back(row);
  }
  for (std::size_t q = 0; q < out.criteria.size(); ++q) {
    std::vector<std::vector<double>> ee(k);
    for (std::size_t t = 0; t < o.trajectories; ++t) {
      for (std::size_t step = 0; step < k; ++step) {
        const std::size_t before = t * (k + 1) + step;
        const std::size_t s = t * k + step;
        ee[moved[s]].push_back((out.values[before + 1][q] - out.values[before][q]) / (sign[s] * delta));
      }
    }
    std::vector<MorrisEffect> effects;
    for (std::size_t j = 0; j < k; ++j) {
      MorrisEffect e{o.ranges[j].key};
      for (double v : ee[j]) e.mu += v, e.mu_star += std::abs(v);
      e.mu /= ee[j].size(), e.mu_star /= ee[j].size();
      double ss = 0.0;
      for (double v : ee[j]) ss += (v - e.mu) * (v - e.mu);
      e.sigma = std::sqrt(ss / (ee[j].size() - 1.0));
      effects.push_back(e);
    }
    out.effects.push_back(effects);
  }
  return out;
}

nlohmann::json morris_to_json(const MorrisResult& r) {
  nlohmann::json j{{"method", "morris"},
                   {"trajectories", r.trajectories},
                   {"levels", r.levels},
                   {"seed", r.seed},
                   {"simulations", r.points.size()},
                   {"ranges", nlohmann::json::array()},
                   {"criteria", nlohmann::json::object()}};
  for (const KeyRange& k : r.ranges) j["ranges"].push_back({{"key", k.key}, {"low", k.low}, {"high", k.high}});
  for (std::size_t q = 0; q < r.criteria.size(); ++q) {
    std::vector<MorrisEffect> e = r.effects[q];
    std::stable_sort(e.begin(), e.end(), [](const MorrisEffect& a, const MorrisEffect& b) { return a.mu_star > b.mu_star; });
    nlohmann::json rows = nlohmann::json::array();
    for (const MorrisEffect& m : e) rows.push_back({{"key", m.key}, {"mu", m.mu}, {"mu_star", m.mu_star}, {"sigma", m.sigma}});
    double lo = r.values.front()[q], hi = lo;
    for (const auto& v : r.values) lo = std::min(lo, v[q]), hi = std::max(hi, v[q]);
    j["criteria"][r.criteria[q]] = {{"keys", rows}, {"min", lo}, {"max", hi}};
  }
  return j;
}

std::string morris_table(const MorrisResult& r) {
  std::string out = printf_string("Morris screening: %zu trajectories, %zu levels, seed %llu, %zu simulations\n", r.trajectories,
                         r.levels, static_cast<unsigned long long>(r.seed), r.points.size());
  for (std::size_t q = 0; q < r.criteria.size(); ++q) {
    std::vector<MorrisEffect> e = r.effects[q];
    std::stable_sort(e.begin(), e.end(), [](const MorrisEffect& a, const MorrisEffect& b) { return a.mu_star > b.mu_star; });
    out += printf_string("\n%s (elementary effects: change over the key's whole range)\n", r.criteria[q].c_str());
    out += printf_string("  %-42s %13s %13s %13s\n", "key", "mu*", "mu", "sigma");
    for (const MorrisEffect& m : e) out += printf_string("  %-42s %13.5g %13.5g %13.5g\n", m.key.c_str(), m.mu_star, m.mu, m.sigma);
  }
  return out;
}

}  // namespace coscad
