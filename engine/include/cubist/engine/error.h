#pragma once
// The two error channels (as in pbrt and Filament):
//  - bugs are asserts (CUBIST_ASSERT), which stay on in release builds;
//  - bad input a user can cause throws InputError, whose message is one line that says
//    what is wrong, where (file, stroke, cell, vertex) and what to do. The executables
//    catch it, print it, remove partial output and exit non-zero.
#include <stdexcept>
#include <string>

namespace cubist {

class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void assertionFailed(const char* expression, const char* file, int line,
                                  const char* message);

}  // namespace cubist

#define CUBIST_ASSERT(expr, message)                                              \
  do {                                                                            \
    if (!(expr)) ::cubist::assertionFailed(#expr, __FILE__, __LINE__, (message)); \
  } while (false)
