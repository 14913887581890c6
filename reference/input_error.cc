#include "reference/input_error.h"

#include <charconv>
#include <cmath>

namespace coscad {

void throw_input_error(const std::string& input, const std::string& expected,
                       const std::string& received) {
  throw InputError(input, expected, received);
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Shortest round-trip digits; plain notation for everyday magnitudes
  // (100000, 0.0254), scientific outside them (1e+13, 4.4e-12).
  char buffer[64];
  const double magnitude = std::abs(value);
  const bool plain = value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e7);
  auto result = plain ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed)
                      : std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_readable(double value, int significant_digits) {
  if (!std::isfinite(value)) return format_number(value);
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant_digits);
  return std::string(buffer, result.ptr);
}

}  // namespace coscad
