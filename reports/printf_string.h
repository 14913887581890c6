// printf into a std::string of any length, for the writers of reports/ and
// the engine's text tables (sensitivity, Morris)
// (the library stays free of fmt, which the installed package does not
// depend on).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace coscad {

[[gnu::format(printf, 1, 2)]] inline std::string printf_string(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

}  // namespace coscad
