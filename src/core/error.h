// Errors in qpole.
//
// One mechanism throughout: input that a user controls (configs, command-line
// values, files) and I/O failures throw qpole::Error, caught once at the CLI
// boundary, which prints the message and exits with status 2. Broken internal
// invariants use QPOLE_CHECK, which aborts with both values printed: they are
// bugs, not user errors.
#ifndef QPOLE_CORE_ERROR_H_
#define QPOLE_CORE_ERROR_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace qpole {

// A failure the user can act on. The message names what was wrong (the key,
// the value, the file) and what is allowed.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A numerical fault during training (NaN or infinite loss or Q-value). The run
// keeps its last good checkpoint; the CLI exits non-zero.
class NumericalError : public Error {
 public:
  using Error::Error;
};

namespace internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* expr,
                              const std::string& detail);

template <typename A, typename B>
std::string DescribePair(const A& a, const B& b) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << a << " vs " << b << ")";
  return out.str();
}
}  // namespace internal

}  // namespace qpole

#define QPOLE_CHECK(cond)                                              \
  do {                                                                 \
    if (!(cond)) ::qpole::internal::CheckFailed(__FILE__, __LINE__,    \
                                                #cond, std::string()); \
  } while (0)

#define QPOLE_CHECK_OP(a, op, b)                                        \
  do {                                                                  \
    if (!((a)op(b)))                                                    \
      ::qpole::internal::CheckFailed(                                   \
          __FILE__, __LINE__, #a " " #op " " #b,                        \
          ::qpole::internal::DescribePair((a), (b)));                   \
  } while (0)

#define QPOLE_CHECK_EQ(a, b) QPOLE_CHECK_OP(a, ==, b)
#define QPOLE_CHECK_LT(a, b) QPOLE_CHECK_OP(a, <, b)
#define QPOLE_CHECK_LE(a, b) QPOLE_CHECK_OP(a, <=, b)
#define QPOLE_CHECK_GE(a, b) QPOLE_CHECK_OP(a, >=, b)

#endif  // QPOLE_CORE_ERROR_H_
