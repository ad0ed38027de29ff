#include "cdem/pcmm/contact_output.hpp"

#include <algorithm>
#include <cmath>

#include "cdem/fem/vtk_io.hpp"

namespace cdem::pcmm {

void write_contact_frame(const std::string& path, const ParticleSolver& ps) {
  const ContactLists& t = ps.touching();
  const ContactLists& c = ps.contacts();
  const std::vector<double>& x = ps.p.x;
  const std::vector<double>& r = ps.p.radius;
  const OverlapSprings& springs = ps.overlap_springs();
  auto in_row = [&c](int i, int j) {
    return std::find(c.nbr.begin() + c.start[i], c.nbr.begin() + c.start[i + 1], j) != c.nbr.begin() + c.start[i + 1];
  };
  std::vector<std::array<int, 2>> lines;
  Field gap{"gap", 1, {}}, force{"overlap_force", 1, {}}, listed{"listed", 1, {}};
  for (int i = 0; i < ps.size(); ++i)
    for (int k = t.start[i]; k < t.start[i + 1]; ++k) {
      const int j = t.nbr[k];
      if (j <= i) continue;
      const double d = std::hypot(x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1]), sum = r[i] + r[j];
      lines.push_back({i, j});
      gap.values.push_back(d - sum);
      // The spring law of particle_overlap.hpp: k ((1 - onset)(R_i + R_j) - d) once it acts (never
      // on coincident centres, which have no direction).
      const double push = springs.k * ((1 - springs.onset) * sum - d);
      force.values.push_back(d > 0 && push > 0 ? push : 0.0);
      listed.values.push_back(in_row(i, j) || in_row(j, i) ? 1.0 : 0.0);
    }
  write_vtu_lines(path, x, lines, {}, {gap, force, listed});
}

}  // namespace cdem::pcmm
