#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

int ParticleSet::add(double px, double py, double r) {
  x.insert(x.end(), {px, py});
  v.insert(v.end(), {0.0, 0.0});
  f.insert(f.end(), {0.0, 0.0});
  radius.push_back(r);
  mass.push_back(0.0);
  return size() - 1;
}

}  // namespace cdem::pcmm
