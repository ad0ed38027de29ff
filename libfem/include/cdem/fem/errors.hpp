#pragma once
// The two kinds of failure a run reports: bad input (named by file, key, element
// or particle) and a run that went unstable (named by step and entity).
#include <stdexcept>
#include <string>

namespace cdem {

// Bad input: an unknown scene key, an out-of-range value, an inverted triangle.
// The message names the file and the key, element or particle at fault.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A run that cannot go on: NaN/Inf, an inverted element, a collapsed time step.
// The message names the step, the entity and what went wrong.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cdem
