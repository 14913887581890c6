// Seeded normal deviates for the lift-error model (thesis 5.3, A.2;
// docs/model.md section 9.2).
//
// Two generators, both driven by std::mt19937_64 so a seed fixes every
// draw and the same build gives the same bits:
//  - mt19937_64: Box-Muller on two uniforms in (0, 1];
//  - twelve_uniform: the thesis's (A.9) Y = sum of 12 uniforms - 6 (zero
//    mean, unit variance, bounded by +-6), standing in for VAX RANDU.
// Uniforms are (u64 >> 11) 2^-53, written out so no library distribution's
// implementation choices enter the numbers.
#pragma once

#include <cstdint>
#include <random>

namespace coscad {

enum class NormalGenerator { mt19937_64, twelve_uniform };

class NormalSource {
 public:
  NormalSource(std::uint64_t seed, NormalGenerator generator);
  // A standard normal deviate.
  double standard();
  // sigma * Y with |Y| <= 3, redrawn until it is (the thesis's 3-sigma band).
  double truncated(double sigma);

 private:
  double uniform_open_closed();  // (0, 1]
  std::mt19937_64 engine_;
  NormalGenerator generator_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Seed of realisation `index` derived from a base seed (splitmix64), so a
// realisation depends only on (seed, index), never on which thread drew it.
std::uint64_t realisation_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace coscad
