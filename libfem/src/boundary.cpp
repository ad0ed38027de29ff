#include "cdem/fem/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdem {

double VelocityFunction::operator()(double time) const {
  switch (kind) {
    case Kind::constant:
      return value;
    case Kind::sine_pulse:
      return (time >= 0 && time <= duration) ? amplitude * std::sin(2 * std::numbers::pi * time / period) : 0.0;
    case Kind::table: {
      if (time <= t.front()) return v.front();
      if (time >= t.back()) return v.back();
      const auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
      const double s = (time - t[k - 1]) / (t[k] - t[k - 1]);
      return v[k - 1] + s * (v[k] - v[k - 1]);
    }
  }
  return 0;
}

}  // namespace cdem
