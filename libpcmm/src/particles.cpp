#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

int ParticleSet::add(const Disc& d) {
  x0.insert(x0.end(), {d.x, d.y});
  x.insert(x.end(), {d.x, d.y});
  v.insert(v.end(), {0.0, 0.0});
  radius.push_back(d.r);
  mass.push_back(0.0);
  stress.push_back({});
  strain.push_back({0, 0, 0});
  plastic_strain.push_back(0.0);
  return size() - 1;
}

}  // namespace cdem::pcmm
