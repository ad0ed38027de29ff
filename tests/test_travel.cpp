// Tests of Travel's patches (libpcmm travel.hpp): a particle set far longer than wide is cut into
// at most one patch per particle, with a grid of at most one square per particle.
#include <gtest/gtest.h>

#include <vector>

#include "cdem/pcmm/travel.hpp"

namespace {

using cdem::pcmm::Travel;

// Six discs of radius 0.05 in a row and one far above them: the bounding box is 0.5 m wide and
// `far` m high. The grid's squares were bounded by the product of the box's sides in squares, which
// is small here while the height alone asks for far / side squares: 2.8e20 squares (beyond an
// int) for far = 4.4e21, a grid of 2e8 squares for far = 3.5e15 (the particle fuzz campaign's
// fuzz/regressions/particles/far_particle_*.csv).
std::vector<double> far_apart(double far) {
  std::vector<double> x;
  for (int i = 0; i < 6; ++i) x.insert(x.end(), {0.1 * i, 0.0});
  x.insert(x.end(), {0.0, far});
  return x;
}

TEST(Travel, FarApartParticlesGetFewPatches) {
  const std::vector<double> radius(7, 0.05);
  for (const double far : {1.0, 3.464101615137546e15, 4.4e21}) {
    Travel t;
    t.set_patches(far_apart(far), radius);
    // Two groups, far apart: the row's patch and the far disc's; never more than one per particle.
    EXPECT_GE(t.num_patches(), 1) << far;
    EXPECT_LE(t.num_patches(), 7) << far;
    // Every particle is in exactly one patch, and patch_start spans them all.
    EXPECT_EQ(t.patch_start(t.num_patches()), 7) << far;
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(t.patch_index()[i], 0) << far;
      EXPECT_LT(t.patch_index()[i], t.num_patches()) << far;
    }
    // The row and the far disc are in different patches once they are more than a square apart.
    if (far > 1e3) {
      EXPECT_NE(t.patch_index()[0], t.patch_index()[6]) << far;
    }
  }
}

}  // namespace
