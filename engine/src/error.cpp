#include "cubist/engine/error.h"

#include <cstdio>
#include <cstdlib>

namespace cubist {

void assertionFailed(const char* expression, const char* file, int line, const char* message) {
  std::fprintf(stderr, "cubist: internal error (a bug, please report it): %s:%d: %s (%s)\n",
               file, line, message, expression);
  std::abort();
}

}  // namespace cubist
