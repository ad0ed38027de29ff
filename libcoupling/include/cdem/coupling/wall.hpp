#pragma once
// A rigid wall (docs/method.md 10): a fixed line segment that points touch through the same spring as
// a block edge. Walls of a container are given counter-clockwise around the material: the
// material lies on the left of from -> to. A gate is a wall removed at a given time.
#include <limits>
#include <string>

namespace cdem::coupling {

struct Wall {
  std::string name;
  double from[2] = {0, 0}, to[2] = {0, 0};
  double removed_at = std::numeric_limits<double>::infinity();  // s; the wall acts while t < removed_at
};

}  // namespace cdem::coupling
