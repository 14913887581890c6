// The two fuzzed entry points, shared by the libFuzzer
// programs (fuzz_case_file.cc, fuzz_inspection_file.cc) and by the plain
// replay program (regression_test.cc), which is built without libFuzzer.
//
// Each takes one input, runs it through the reader and everything that
// validates what the reader produced, and returns normally when the input
// was accepted or rejected with coscad::InputError. Any other exception, a
// crash, a sanitizer report or a hang is a finding.
#pragma once

#include <cstddef>
#include <cstdint>

namespace coscad::fuzz {

// Inputs larger than this are skipped: the readers take small hand-written
// files, and big inputs only slow the fuzzer down.
inline constexpr std::size_t kMaxInputBytes = 64 * 1024;

// Returns 0 for an input that was run, -1 for one skipped (too large);
// libFuzzer keeps no input for which the callback returns -1.
int case_file_one_input(const std::uint8_t* data, std::size_t size);
int inspection_file_one_input(const std::uint8_t* data, std::size_t size);

}  // namespace coscad::fuzz
