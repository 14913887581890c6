// Bad-input reporting shared by every layer.
//
// Standard: a bad input stops with one line that names the input, the
// expected range and unit, and the value received. InputError carries that
// line; nothing catches it except the command-line layer, which prints it
// and exits non-zero before any output file is written.
#pragma once

#include <stdexcept>
#include <string>

namespace coscad {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "<input>: expected <expected>, got <received>", its parts kept for
  // callers that want them (the Python module's InputError.key, .expected
  // and .got); empty for an error made from a message alone.
  InputError(const std::string& input, const std::string& expected, const std::string& received)
      : std::runtime_error(input + ": expected " + expected + ", got " + received),
        input(input),
        expected(expected),
        received(received) {}
  std::string input, expected, received;
};

// "<input>: expected <expected>, got <received>"
[[noreturn]] void throw_input_error(const std::string& input, const std::string& expected,
                                    const std::string& received);

// Shortest round-trip text of a double, for messages and JSON-free output:
// a value as it was written (an input echoed back, a range's bound).
std::string format_number(double value);

// A computed number as a person reads it in a message: 6 significant digits,
// like printf's %.6g (2.000001e-06 for 2e-6 + 1e-12, 0.000250161), so a sum
// or a mean does not print its binary rounding (2.0000009999999997e-06).
// Values compared at a finer tolerance (a table's lifts, within two of its
// roundings) take more digits: 10 show any lift a table writes (up to 1 m to
// 1e-10 m) and drop a conversion's rounding (1.31 mm as 0.00131 m, not
// 0.0013100000000000002).
std::string format_readable(double value, int significant_digits = 6);

}  // namespace coscad
