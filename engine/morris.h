// Global sensitivity over tolerance ranges: Morris elementary effects
// (M. D. Morris, "Factorial sampling plans for preliminary computational
// experiments", Technometrics 33(2), 1991; the mu* of Campolongo, Cariboni
// and Saltelli, 2007). Each key k has a range [low, high]; in the unit cube
// u_k = (x_k - low) / (high - low) on a grid of p levels, a trajectory
// starts at a random grid point and moves one key at a time (in a random
// order) by Delta = p / (2 (p - 1)), up where it can and down otherwise. The
// elementary effect of key k is (f(after) - f(before)) / (+-Delta): the
// change of f over the key's whole range, at that rate. Over r
// trajectories: mu (mean), mu* (mean of |EE|) and sigma (standard
// deviation, n - 1) per key and criterion.
// Trajectory t draws from its own generator (seeded from seed and t), the
// r (k + 1) runs go in parallel (threads and MPI ranks, as the Monte Carlo
// does: engine/parallel.h, engine/distributed.h), and the statistics are
// taken in index order: the result is the same to the bit for any number of
// threads or ranks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

struct KeyRange {
  std::string key;
  double low = 0.0, high = 0.0;
};

// A ranges file: lines "key,low,high" ('#' comments, blank lines and a
// header line "key,low,high" allowed). Throws InputError naming the file
// and line for a malformed line, an unknown or non-numeric key, low >= high,
// or a bound outside the key's range.
std::vector<KeyRange> read_ranges_file(const std::string& path);
std::vector<KeyRange> parse_ranges(const std::string& text, const std::string& source);

struct MorrisOptions {
  std::vector<KeyRange> ranges;
  std::vector<std::string> criteria;  // empty: every numeric criterion of the first run, flags and angles left out
  std::size_t trajectories = 10;
  std::size_t levels = 4;  // even, >= 2
  std::uint64_t seed = 1;
  unsigned threads = 0;
};

struct MorrisEffect {
  std::string key;
  double mu = 0.0, mu_star = 0.0, sigma = 0.0;
};

struct MorrisResult {
  std::vector<KeyRange> ranges;
  std::size_t trajectories = 0, levels = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> criteria;
  std::vector<std::vector<MorrisEffect>> effects;  // [criterion][key], in the ranges' order
  std::vector<std::vector<double>> points;         // the unit-cube points, run order
  std::vector<std::vector<double>> values;         // [point][criterion]
};

MorrisResult morris_screening(const Case& c, const MorrisOptions& o);
nlohmann::json morris_to_json(const MorrisResult& r);
// One block per criterion, keys sorted by mu*, largest first.
std::string morris_table(const MorrisResult& r);

}  // namespace coscad
