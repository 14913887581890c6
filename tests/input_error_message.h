// The message of the InputError a call throws (tests of bad input compare
// it with the text a user reads).
#pragma once

#include <functional>
#include <string>

#include "reference/input_error.h"

namespace coscad::test {

inline std::string message_of(const std::function<void()>& f, const std::string& none = "(no InputError)") {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return none;
}

}  // namespace coscad::test
