#pragma once
// Two kinds of errors, never mixed (style G8):
//  - InputError: bad input, I/O, non-convergence. Always on; apps turn it into exit code 2.
//  - SimulationError: the state became invalid at run time (NaN, lost particle). Exit code 3.
//  - DEM_ASSERT: programming errors, compiled out with NDEBUG.
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds a message from stream-able parts: cat("restitution = ", e, " must be in [0,1]").
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream out;
  out.precision(10);
  (out << ... << parts);
  return out.str();
}

}  // namespace dem

#ifdef NDEBUG
#define DEM_ASSERT(cond, msg) ((void)0)
#else
#define DEM_ASSERT(cond, msg)                                                             \
  do {                                                                                    \
    if (!(cond))                                                                          \
      throw std::logic_error(std::string("DEM_ASSERT failed: ") + #cond + " (" + (msg) + \
                             ") at " + __FILE__ + ":" + std::to_string(__LINE__));       \
  } while (false)
#endif
