#include "vtk_legacy_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cdem/fem/errors.hpp"

// VTK 9.1's legacy reader (vtkUnstructuredGridReader::ReadMeshSimple, vtkDataReader) trusts the
// counts a file declares: it calls Delete on a FIELD section it failed to read (a null pointer),
// reads "CELLS 2 0" into an empty buffer, copies cells past the end of a CELLS section whose cell
// sizes exceed it, and allocates what CELL_TYPES declares (an input for each:
// fuzz/regressions/mesh/legacy_*.vtk). This walk reads the file as that reader does
// (whitespace-separated words after the two header lines, keywords in lower case by prefix; a
// binary section after the rest of its keyword's line, big-endian) and refuses those sections.
namespace cdem {
namespace {

class LegacyWalk {
 public:
  explicit LegacyWalk(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    std::error_code ec;
    bytes_ = static_cast<double>(std::filesystem::file_size(path, ec));
    std::string line;
    std::getline(in_, line);  // "# vtk DataFile Version x.y"
    if (const auto v = line.find("Version"); v != std::string::npos) version_ = std::atoi(line.c_str() + v + 7);
    std::getline(in_, line);  // the title
  }

  void run() {
    std::string w;
    if (!word(w)) return;
    binary_ = w.starts_with("binary");
    bool dataset = false;
    while (word(w)) {
      if (w.starts_with("point_data") || w.starts_with("cell_data")) return;  // no more topology
      if (w.starts_with("dataset")) {
        dataset = true;
        if (!word(w)) return;  // the dataset's type
      } else if (dataset && w.starts_with("field")) {
        fail("a FIELD section in the dataset, before its POINT_DATA and CELL_DATA, is not supported in legacy "
             ".vtk meshes (VTK 9.1's reader fails on some); remove it or use .vtu");
      } else if (w.starts_with("points")) {
        if (!points()) return;
      } else if (w.starts_with("cells")) {
        if (!cells()) return;
      } else if (w.starts_with("cell_types")) {
        cell_types();
        return;
      } else {
        return;  // VTK reports an unknown keyword itself
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

  bool word(std::string& w) {
    if (!(in_ >> w)) return false;
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    return true;
  }
  // Numbers are read as VTK reads them, with the stream's operator>>: "-0.33" is the count 0,
  // and ".33" is left for the next read.
  bool count(const char* what, long long& n) {
    if (!(in_ >> n)) return false;  // VTK reports what it cannot read
    if (n < 0) fail(std::string(what) + " count " + std::to_string(n) + " is negative");
    return true;
  }
  // A section of `values` numbers of `width` bytes each (binary) or of at least two characters
  // (ASCII: a digit and a separator) must fit in the file.
  void fits(const char* what, long long values, int width) const {
    if (static_cast<double>(values) * (binary_ ? width : 2) > bytes_)
      fail(std::string(what) + " declares " + std::to_string(values) + " values, more than the file's " +
           std::to_string(static_cast<long long>(bytes_)) + " bytes hold");
  }
  static int width_of(const std::string& type) {
    if (type == "bit" || type == "char" || type == "unsigned_char") return 1;
    if (type == "short" || type == "unsigned_short") return 2;
    if (type == "int" || type == "unsigned_int" || type == "float") return 4;
    if (type == "long" || type == "unsigned_long" || type == "double" || type == "vtkidtype" ||
        type == "vtktypeint64" || type == "vtktypeuint64")
      return 8;
    return 0;
  }
  // Skips `values` numbers of `width` bytes (binary: after the rest of the keyword's line).
  bool skip(long long values, int width) {
    if (binary_) {
      in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      in_.seekg(values * width, std::ios::cur);
      return static_cast<bool>(in_);
    }
    // VTK stops at what is no number, warns, and reads on from there for the next keyword.
    double x;
    for (long long i = 0; i < values; ++i)
      if (!(in_ >> x)) {
        in_.clear();
        return true;
      }
    return true;
  }

  bool points() {
    long long n = 0;
    std::string type;
    if (!count("POINTS", n) || !word(type)) return false;
    const int width = width_of(type);
    if (width == 0) return false;
    fits("POINTS", 3 * n, width);
    return skip(3 * n, width);
  }

  bool cells() {
    long long n = 0, size = 0;
    if (!count("CELLS", n) || !count("CELLS", size)) return false;
    cells_ = n;
    if (version_ >= 5) {  // offsets and connectivity arrays, each with its own count: left to VTK
      fits("CELLS", n + size, 4);
      return false;
    }
    fits("CELLS", size, 4);
    // The sizes: each cell is its point count k and k point ids, n cells in `size` numbers.
    std::vector<std::int64_t> v(static_cast<std::size_t>(size));
    if (binary_) {
      in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      for (auto& x : v) {
        unsigned char b[4];
        if (!in_.read(reinterpret_cast<char*>(b), 4)) fail("the CELLS section holds fewer than its " + std::to_string(size) + " numbers");
        x = static_cast<std::int32_t>(std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | b[3]);
      }
    } else {
      for (auto& x : v) {
        int k = 0;  // VTK reads the legacy cells as int
        if (!(in_ >> k)) fail("the CELLS section holds fewer than its " + std::to_string(size) + " integers");
        x = k;
      }
    }
    long long at = 0;
    for (long long c = 0; c < n; ++c) {
      if (at >= size || v[at] < 0 || v[at] >= size - at)
        fail("cell " + std::to_string(c) + " of CELLS does not fit in its " + std::to_string(size) + " numbers");
      at += 1 + v[at];
    }
    if (at != size)
      fail("the CELLS section's " + std::to_string(n) + " cells take " + std::to_string(at) + " of its " +
           std::to_string(size) + " numbers");
    return true;
  }

  void cell_types() {
    long long n = 0;
    if (!count("CELL_TYPES", n)) return;
    if (cells_ >= 0 && n != cells_)
      fail("CELL_TYPES counts " + std::to_string(n) + " cells, CELLS " + std::to_string(cells_));
    fits("CELL_TYPES", n, 4);
  }

  std::string path_;
  std::ifstream in_;
  double bytes_ = 0;
  int version_ = 0;
  bool binary_ = false;
  long long cells_ = -1;
};

}  // namespace

void check_legacy_mesh_file(const std::string& path) { LegacyWalk(path).run(); }

}  // namespace cdem
