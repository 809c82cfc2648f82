#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace qpole::internal {

void CheckFailed(const char* file, int line, const char* expr,
                 const std::string& detail) {
  std::fprintf(stderr, "%s:%d: check failed: %s %s\n", file, line, expr,
               detail.c_str());
  std::abort();
}

}  // namespace qpole::internal
