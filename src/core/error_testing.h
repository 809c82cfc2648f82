// For tests: the message of the qpole::Error a call throws.
#ifndef QPOLE_CORE_ERROR_TESTING_H_
#define QPOLE_CORE_ERROR_TESTING_H_

#include <functional>
#include <string>

#include "core/error.h"

namespace qpole {

// f()'s Error message, or "" when it throws none (other exceptions pass).
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace qpole

#endif  // QPOLE_CORE_ERROR_TESTING_H_
