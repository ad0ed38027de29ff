// The elastic test of the Mohr-Coulomb return (mohr_coulomb.hpp), alone and in lanes.
#include <algorithm>
#include <cmath>

#include "cdem/fem/mohr_coulomb.hpp"

namespace cdem {

namespace {

// The test of mohr_coulomb_return's fast path: the in-plane principal stresses from Mohr's circle
// (centre c, radius r; a plain square root, not std::hypot: hypot's overflow guard cost a fifth of
// a plastic run, and stresses never come near 1e150), then whether the largest of the nine yield
// functions (mohr_coulomb.cpp's max_yield) is within the tolerance (kMohrCoulombRelTol times its
// stress_scale). One template for one trial (T = double) and for kCstLanes at once (T = Lanes,
// GCC's vector type), with std::max's and std::abs's rules written out so that no lane branches,
// and this file compiled without fused multiply-adds (CMakeLists.txt): both round every operation
// alike, so a trial gets the same answer alone or in a batch. A non-finite trial (an element that
// collapsed this step) counts as admissible: it is left as it is, and the solver's guards then
// stop the run naming the element, instead of the return throwing inside a parallel loop.
inline double root(double v) { return std::sqrt(v); }
inline Lanes root(Lanes v) {
  for (int l = 0; l < kCstLanes; ++l) v[l] = std::sqrt(v[l]);
  return v;
}
template <class T>
T larger(T a, T b) { return a < b ? b : a; }
template <class T>
T magnitude(T a) { return a < 0 ? -a : a; }

// True (a lane mask for Lanes) where the trial is admissible.
template <class T>
auto admissible(T xx, T yy, T xy, T zz, const Material& m, double t_eff) {
  const T c = 0.5 * (xx + yy), h = 0.5 * (xx - yy);
  const T r = root(h * h + xy * xy);
  const T s[3] = {c + r, c - r, zz};
  const double floor = std::max({std::abs(m.C), std::abs(m.T), 1.0});
  const T scale = larger(larger(larger(magnitude(s[0]), magnitude(s[1])), magnitude(s[2])), T{} + floor);
  const double kmc = 2 * m.C * m.cos_phi;
  T f = T{} - 1e300;
  for (int i = 0; i < 3; ++i) {
    f = larger(f, s[i] - t_eff);
    for (int j = 0; j < 3; ++j)
      if (i != j) f = larger(f, (s[i] - s[j]) + (s[i] + s[j]) * m.sin_phi - kmc);
  }
  const T sum = xx + yy + xy + zz;
  return (f <= kMohrCoulombRelTol * scale) | !(sum - sum == 0);
}

}  // namespace

bool mohr_coulomb_admissible(const Stress& st, const Material& m) {
  return admissible(st.xx, st.yy, st.xy, st.zz, m, mohr_coulomb_tension_limit(m));
}

void mohr_coulomb_elastic_lanes(const Stress (&trial)[kCstLanes], const Material& m, long (&elastic)[kCstLanes]) {
  Lanes xx, yy, xy, zz;
  for (int l = 0; l < kCstLanes; ++l) xx[l] = trial[l].xx, yy[l] = trial[l].yy, xy[l] = trial[l].xy, zz[l] = trial[l].zz;
  const auto ok = admissible(xx, yy, xy, zz, m, mohr_coulomb_tension_limit(m));
  for (int l = 0; l < kCstLanes; ++l) elastic[l] = ok[l] != 0;
}

}  // namespace cdem
