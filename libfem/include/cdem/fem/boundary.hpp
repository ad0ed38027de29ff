#pragma once
// Boundary conditions of docs/method.md section 10 that are functions of time.
#include <string>
#include <vector>

namespace cdem {

// A prescribed velocity component as a function of time.
struct VelocityFunction {
  enum class Kind { constant, sine_pulse, table };
  Kind kind = Kind::constant;
  double value = 0;       // constant
  double amplitude = 0;   // sine_pulse: amplitude * sin(2 pi t / period) for 0 <= t <= duration, else 0
  double period = 0;
  double duration = 0;
  std::vector<double> t, v;  // table: piecewise linear, held constant outside [t.front(), t.back()]

  double operator()(double time) const;
};

}  // namespace cdem
