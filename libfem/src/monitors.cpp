#include "cdem/fem/monitors.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "cdem/fem/checkpoint.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/errors.hpp"

namespace cdem {

int block_index(const BlockSolver& b, const std::string& name) {
  for (std::size_t i = 0; i < b.blocks().size(); ++i)
    if (b.blocks()[i].name == name) return static_cast<int>(i);
  throw InputError("no block named '" + name + "'");
}

std::vector<int> select_nodes(const BlockSolver& b, const Selection& s) {
  const int bi = block_index(b, s.block);
  if (!s.side.empty()) return b.side_nodes(bi, s.side, s.tol);
  return b.box_nodes(bi, s.box[0] - s.tol, s.box[1] - s.tol, s.box[2] + s.tol, s.box[3] + s.tol);
}

MaterialPoint locate(const BlockSolver& b, double px, double py) {
  MaterialPoint best;
  double best_min = -1e300;
  // The element whose smallest barycentric weight is largest: inside if >= 0, and a point on a
  // shared edge goes to the first such element in index order.
  for (int e = 0; e < b.num_elements(); ++e) {
    double xe[6];
    gather_corners(b.x0.data(), b.tri[e].data(), xe);
    const double a2 = cst_gradients(xe).twice_area;
    double w[3];
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      w[k] = ((xe[2 * i] - px) * (xe[2 * j + 1] - py) - (xe[2 * j] - px) * (xe[2 * i + 1] - py)) / a2;
    }
    const double mn = std::min({w[0], w[1], w[2]});
    if (mn > best_min + 1e-12) {
      best_min = mn;
      best.element = e;
      for (int k = 0; k < 3; ++k) best.w[k] = w[k];
    }
  }
  if (best_min < -1e-9) best.element = -1;
  return best;
}

double point_value(const BlockSolver& b, const MaterialPoint& p, const std::string& q) {
  const auto& t = b.tri[p.element];
  double v = 0;
  for (int k = 0; k < 3; ++k) {
    const int n = t[k];
    double f;
    if (q == "ux") f = b.x[2 * n] - b.x0[2 * n];
    else if (q == "uy") f = b.x[2 * n + 1] - b.x0[2 * n + 1];
    else if (q == "vx") f = b.v[2 * n];
    else if (q == "vy") f = b.v[2 * n + 1];
    else if (q == "gamma_p") f = b.nodal_plastic_strain(n);
    else {
      const Stress s = b.nodal_stress(n);
      if (q == "sxx") f = s.xx;
      else if (q == "syy") f = s.yy;
      else if (q == "sxy") f = s.xy;
      else if (q == "szz") f = s.zz;
      else if (q == "p") f = (s.xx + s.yy + s.zz) / 3.0;
      else throw std::invalid_argument("unknown point quantity '" + q + "'");
    }
    v += p.w[k] * f;
  }
  return v;
}

BlockMonitors::BlockMonitors(const Scene& scene, const BlockSolver& blocks) : Monitors(scene.profile), b_(blocks) {
  for (const auto& pm : scene.points) {
    Probe p{locate(blocks, pm.at[0], pm.at[1]), pm.quantities};
    if (p.at.element < 0)
      throw InputError(scene.file + ": monitor '" + pm.name + "' at (" + std::to_string(pm.at[0]) + ", " +
                       std::to_string(pm.at[1]) + ") lies in no element");
    for (const auto& q : pm.quantities) columns_.push_back(pm.name + "." + q);
    probes_.push_back(p);
  }
  for (const auto& r : scene.reactions) {
    reaction_nodes_.push_back(select_nodes(blocks, r.where));
    if (reaction_nodes_.back().empty())
      throw InputError(scene.file + ": reaction monitor '" + r.name + "' selects no node");
    for (const char* q : {".rx", ".ry", ".ux", ".uy"}) columns_.push_back(r.name + q);
  }
  if (profile_.enabled)
    for (int i = 0; i < profile_.n; ++i) {
      const double y = profile_y(i);
      profile_points_.push_back(locate(blocks, profile_.x, y));
      if (profile_points_.back().element < 0)
        throw InputError(scene.file + ": profile point (" + std::to_string(profile_.x) + ", " + std::to_string(y) +
                         ") lies in no element");
    }
}

void Monitors::sample(double t) {
  std::vector<double> row{t};
  const std::vector<double> v = values();
  row.insert(row.end(), v.begin(), v.end());
  if (csv_.is_open()) csv_.add(row);
  rows_.push_back(std::move(row));
}

void Monitors::save(CheckpointWriter& w) const {
  w("columns", columns_);
  w("rows", rows_);
}

void Monitors::load(CheckpointReader& r) {
  std::vector<std::string> columns;
  r("columns", columns);
  if (columns != columns_)
    throw InputError("checkpoint '" + r.path() + "' holds " + std::to_string(columns.size()) +
                     " monitor columns; this run has " + std::to_string(columns_.size()));
  r("rows", rows_);
}

std::vector<double> BlockMonitors::values() const {
  std::vector<double> row;
  for (const auto& p : probes_)
    for (const auto& q : p.quantities) row.push_back(point_value(b_, p.at, q));
  for (const auto& nodes : reaction_nodes_) {
    const auto r = b_.reaction(nodes);
    double u[2] = {0, 0};
    for (int n : nodes)
      for (int c = 0; c < 2; ++c) u[c] += (b_.x[2 * n + c] - b_.x0[2 * n + c]) / nodes.size();
    row.insert(row.end(), {r[0], r[1], u[0], u[1]});
  }
  return row;
}

std::vector<double> Monitors::series(const std::string& column) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == column) {
      std::vector<double> s;
      for (const auto& r : rows_) s.push_back(r[c]);
      return s;
    }
  throw std::invalid_argument("no monitor column '" + column + "'");
}

void Monitors::stream_csv(const std::string& path) {
  csv_ = CsvRows(path, columns_);
  for (const auto& r : rows_) csv_.add(r);
}

std::vector<ProfileRow> BlockMonitors::profile() const {
  std::vector<ProfileRow> rows;
  for (std::size_t i = 0; i < profile_points_.size(); ++i) {
    const auto& p = profile_points_[i];
    const double y = profile_y(static_cast<int>(i));
    rows.push_back({y, point_value(b_, p, "ux"), point_value(b_, p, "uy"), point_value(b_, p, "sxx"),
                    point_value(b_, p, "syy"), point_value(b_, p, "sxy")});
  }
  return rows;
}

void Monitors::write_profile_csv(const std::string& path) const {
  std::ofstream out(path);
  out.precision(10);
  out << "y,ux,uy,sxx,syy,sxy\n";
  for (const auto& r : profile()) out << r.y << "," << r.ux << "," << r.uy << "," << r.sxx << "," << r.syy << "," << r.sxy << "\n";
}

}  // namespace cdem
