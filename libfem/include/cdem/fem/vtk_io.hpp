#pragma once
// Mesh input and result output in VTK formats, through VTK's own readers and writers.
// This header deliberately includes no VTK header, so only vtk_io.cpp depends on VTK's
// include paths and code using these functions builds without them.
#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "cdem/fem/mesh.hpp"

namespace cdem {

// One output array, attached to points or to cells.
struct Field {
  std::string name;            // written exactly as given; must be non-empty and unique per frame
  int components = 1;          // 1 scalar; 2 vectors are written as 3 components (z = 0) so ParaView
                               // shows them as vectors; any other count is written as is
  std::vector<double> values;  // components * count, interleaved
};

// Reads a triangle mesh from .vtu (XML) or .vtk (legacy unstructured grid); 2D, z ignored.
// Vertex and line cells (the boundary markers mesh generators such as gmsh write) are skipped.
// A missing or unreadable file, an unknown extension or any other non-triangle cell is an InputError
// naming the file (and the cell index), and so is a legacy file with one of the malformed sections
// on which VTK 9.1's reader crashes (a dataset FIELD, counts the file cannot hold, cells that do
// not add up: vtk_legacy_check.hpp), and a .vtu array of more than a million components (VTK's
// reader walks them all: vtk_io.cpp). Then runs
// check_mesh(mesh, path), so an inverted or degenerate triangle is rejected with its element index.
TriMesh read_mesh(const std::string& path);

// Writes a triangle mesh (for meshes/ files) as .vtu, without any fields.
void write_mesh(const std::string& path, const TriMesh& mesh);

// One output frame: triangles with point data and cell data, as .vtu (appended binary data).
// Throws std::runtime_error, before anything is written, if a field has the wrong size, an empty
// or repeated name, or any value is NaN/Inf (never write NaN into output), naming the field and
// the index; likewise for non-finite coordinates and node indices out of range.
void write_vtu(const std::string& path, const std::vector<double>& xy,
               const std::vector<std::array<int, 3>>& tri, const std::vector<Field>& point_data,
               const std::vector<Field>& cell_data);

// Particles as VTK_VERTEX cells (one per point) with point data, as .vtu; same checks.
void write_vtu_points(const std::string& path, const std::vector<double>& xy,
                      const std::vector<Field>& point_data);

// Line segments (VTK_LINE cells, each naming two points) with point and cell data, as .vtu; the
// same checks as write_vtu. Contact networks and springs are drawn this way.
void write_vtu_lines(const std::string& path, const std::vector<double>& xy,
                     const std::vector<std::array<int, 2>>& lines, const std::vector<Field>& point_data,
                     const std::vector<Field>& cell_data);

// A ParaView .pvd collection listing frames: <DataSet timestep="t" part="p" file="relative.vtu"/>.
// VTK has no writer for a file series (the .pvd format belongs to ParaView), so this small XML
// file is written by hand.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path);
  // `relative_file` is relative to the .pvd's directory, so the output folder can be moved.
  void add(double time, const std::string& relative_file, int part = 0);
  // Rewrites the whole file (through a temporary file renamed into place, so a reader never sees
  // half a file); call after each frame so a crashed run still has a valid series.
  void write() const;
  // The frames so far, for a checkpoint (checkpoint.hpp).
  template <class A, class S> static void fields(A& a, S& s) {
    std::vector<double> time;
    std::vector<std::string> file;
    std::vector<int> part;
    for (const Entry& e : s.entries_) time.push_back(e.time), file.push_back(e.file), part.push_back(e.part);
    a("time", time), a("file", file), a("part", part);
    if constexpr (!std::is_const_v<S>) {
      s.entries_.clear();
      for (std::size_t k = 0; k < time.size() && k < file.size() && k < part.size(); ++k)
        s.entries_.push_back({time[k], file[k], part[k]});
    }
  }

 private:
  struct Entry {
    double time;
    std::string file;
    int part;
  };
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace cdem
