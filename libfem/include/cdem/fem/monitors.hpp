#pragma once
// Monitors of a block run: point probes that follow the material point where they start, node
// sets (the sum of their reaction forces rx, ry and their mean displacement ux, uy), and a
// vertical line profile. Columns of monitors.csv are `t`,
// then `<monitor>.<quantity>` (docs/design.md output conventions).
#include <array>
#include <string>
#include <vector>

#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/csv_rows.hpp"
#include "cdem/fem/scene.hpp"

namespace cdem {

class CheckpointWriter;
class CheckpointReader;

// A material point of a block: its element and barycentric weights in the reference mesh.
struct MaterialPoint {
  int element = -1;
  double w[3] = {0, 0, 0};
};

// Locates (x, y) in the reference configuration; element -1 if it lies in no element.
MaterialPoint locate(const BlockSolver& b, double x, double y);

// The value of a point quantity (see point_quantities()) at a material point.
double point_value(const BlockSolver& b, const MaterialPoint& p, const std::string& quantity);

struct ProfileRow {
  double y, ux, uy, sxx, syy, sxy;
};

// A table of monitor samples: `t`, then one column per monitored quantity. The block and the
// particle monitors fill it; writing and looking up are shared.
class Monitors {
 public:
  virtual ~Monitors() = default;
  void sample(double t);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  std::vector<double> series(const std::string& column) const;  // throws if there is no such column
  // Writes the columns and the rows so far to `path` (monitors.csv), and every later sample as it
  // is taken (csv_rows.hpp), so that a killed run keeps its rows.
  void stream_csv(const std::string& path);
  // The vertical line profile at the current state (ProfileSpec), if the scene asks for one.
  virtual std::vector<ProfileRow> profile() const = 0;
  bool has_profile() const { return profile_.enabled; }
  void write_profile_csv(const std::string& path) const;
  // The samples so far, for a checkpoint (checkpoint.hpp); load refuses other columns.
  void save(CheckpointWriter& w) const;
  void load(CheckpointReader& r);

 protected:
  explicit Monitors(const ProfileSpec& p) : profile_(p) { columns_.push_back("t"); }
  virtual std::vector<double> values() const = 0;  // one row's values after t
  double profile_y(int i) const { return profile_.y0 + (profile_.y1 - profile_.y0) * i / (profile_.n - 1); }
  ProfileSpec profile_;
  std::vector<std::string> columns_;

 private:
  std::vector<std::vector<double>> rows_;
  CsvRows csv_;
};

class BlockMonitors final : public Monitors {
 public:
  BlockMonitors(const Scene& scene, const BlockSolver& blocks);
  std::vector<ProfileRow> profile() const override;

 private:
  std::vector<double> values() const override;
  const BlockSolver& b_;
  struct Probe {
    MaterialPoint at;
    std::vector<std::string> quantities;
  };
  std::vector<Probe> probes_;
  std::vector<std::vector<int>> reaction_nodes_;
  std::vector<MaterialPoint> profile_points_;
};

// The nodes a selection names.
std::vector<int> select_nodes(const BlockSolver& b, const Selection& s);
int block_index(const BlockSolver& b, const std::string& name);

}  // namespace cdem
