#include "cdem/fem/vtk_io.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "cdem/fem/errors.hpp"
#include "vtk_legacy_check.hpp"

namespace cdem {
namespace {

// VTK reports failures through vtkErrorMacro, which prints to the console and carries on, rather
// than by exceptions or return values. Observing ErrorEvent on the reader or writer both keeps the
// message off the console and lets us turn the first one into an exception that names the file.
class ErrorCatcher : public vtkCommand {
 public:
  static ErrorCatcher* New() { return new ErrorCatcher; }

  void Execute(vtkObject*, unsigned long, void* call_data) override {
    if (seen) return;  // the first error is the cause; later ones are consequences
    seen = true;
    if (call_data) message = tidy(static_cast<const char*>(call_data));
  }

  bool seen = false;
  std::string message;

 private:
  // A VTK message reads "ERROR: In <source file>, line N\n<class> (<address>): <text>\n\n";
  // only <text> means anything to a user.
  static std::string tidy(std::string m) {
    if (const auto p = m.find("): "); p != std::string::npos) m.erase(0, p + 3);
    while (!m.empty() && std::isspace(static_cast<unsigned char>(m.back()))) m.pop_back();
    return m;
  }
};

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string because(const ErrorCatcher& errors) {
  return errors.message.empty() ? std::string() : ": " + errors.message;
}

// Copies a VTK grid into a TriMesh, rejecting anything that is not a triangle.
TriMesh to_tri_mesh(vtkUnstructuredGrid* grid, const std::string& path) {
  const vtkIdType num_points = grid->GetNumberOfPoints();
  if (num_points > std::numeric_limits<int>::max())
    throw InputError(path + ": too many points (" + std::to_string(num_points) + ")");
  TriMesh mesh;
  mesh.xy.resize(2 * static_cast<std::size_t>(num_points));
  for (vtkIdType i = 0; i < num_points; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    // check_mesh cannot catch these: a NaN area compares false against its tolerance.
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw InputError(path + ": point " + std::to_string(i) + " has a non-finite coordinate");
    mesh.xy[2 * i] = p[0];
    mesh.xy[2 * i + 1] = p[1];  // z is ignored: the solver is 2D
  }

  const vtkIdType num_cells = grid->GetNumberOfCells();
  mesh.tri.reserve(static_cast<std::size_t>(num_cells));
  for (vtkIdType c = 0; c < num_cells; ++c) {
    const int type = grid->GetCellType(c);
    // Mesh generators (gmsh among them) also write the boundary's lines and points as cells:
    // they carry no area, so they are skipped; triangles are numbered in file order without them.
    if (type == VTK_VERTEX || type == VTK_POLY_VERTEX || type == VTK_LINE || type == VTK_POLY_LINE) continue;
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    grid->GetCellPoints(c, npts, pts);
    if (type != VTK_TRIANGLE || npts != 3) {
      const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
      std::ostringstream os;
      os << path << ": cell " << c << " is a " << (name ? name : "cell") << " (VTK cell type " << type
         << ", " << npts << " points); only triangles (VTK_TRIANGLE = " << VTK_TRIANGLE
         << ") are supported";
      throw InputError(os.str());
    }
    for (int k = 0; k < 3; ++k) {
      // Checked here, before narrowing to int; check_mesh then sees only valid indices.
      if (pts[k] < 0 || pts[k] >= num_points) {
        std::ostringstream os;
        os << path << ": cell " << c << " names point " << pts[k] << ", but the file has " << num_points
           << " points";
        throw InputError(os.str());
      }
    }
    mesh.tri.push_back({static_cast<int>(pts[0]), static_cast<int>(pts[1]), static_cast<int>(pts[2])});
  }
  return mesh;
}

// VTK 9.1's XML reader (vtkXMLReader::CreateArray) looks up a ComponentName attribute for every one
// of a DataArray's NumberOfComponents before it reads a value, so NumberOfComponents="333...3"
// held it for minutes (fuzz/regressions/mesh/xml_components_hang.vtu). No array of a mesh file
// needs more than kMaxComponents: more is refused before VTK reads the file. The attribute is
// found in the file's text as VTK's parser gives it (either quote, blanks and a sign before the
// digits); a match inside appended binary data can only refuse a file, never let one through.
constexpr long long kMaxComponents = 1000000;

void check_xml_components(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::string key = "NumberOfComponents=";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    std::size_t i = at + key.size();
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) continue;
    ++i;
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == '+')) ++i;
    long long c = 0;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && c <= kMaxComponents; ++i)
      c = 10 * c + (text[i] - '0');
    if (c > kMaxComponents)
      throw InputError(path + ": a DataArray declares more than " + std::to_string(kMaxComponents) +
                       " components (NumberOfComponents), which no mesh file needs");
  }
}

// Runs a reader. The counts a file declares size VTK's arrays, and some of its allocations throw
// std::bad_alloc rather than report (a .vtu declaring 1.1e17 cell offsets:
// fuzz/regressions/mesh/xml_huge_count_allocation.vtu). That is the file's fault.
template <class Reader>
void update(Reader& reader, const ErrorCatcher& errors, const std::string& path) {
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": cannot read the mesh: it declares more data than memory holds" + because(errors));
  }
}

// ---- writing ----

vtkSmartPointer<vtkPoints> make_points(const std::vector<double>& xy, const std::string& path) {
  if (xy.size() % 2 != 0)
    throw std::runtime_error(path + ": coordinate array has odd length " + std::to_string(xy.size()));
  const vtkIdType n = static_cast<vtkIdType>(xy.size() / 2);
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();  // the default is float, which would round the coordinates
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const double x = xy[2 * i], y = xy[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y))
      throw std::runtime_error(path + ": point " + std::to_string(i) + " has a non-finite coordinate (" +
                               std::to_string(x) + ", " + std::to_string(y) + ")");
    points->SetPoint(i, x, y, 0.0);
  }
  return points;
}

// Checks one field and converts it into a VTK array; `kind` is "point" or "cell".
vtkSmartPointer<vtkDoubleArray> make_array(const Field& f, vtkIdType count, const char* kind,
                                           const std::string& path) {
  const std::string where = path + ": " + kind + " field '" + f.name + "'";
  if (f.name.empty()) throw std::runtime_error(path + ": a " + kind + " field has an empty name");
  if (f.components < 1)
    throw std::runtime_error(where + " has " + std::to_string(f.components) + " components");
  const std::size_t expected = static_cast<std::size_t>(f.components) * static_cast<std::size_t>(count);
  if (f.values.size() != expected) {
    std::ostringstream os;
    os << where << " has " << f.values.size() << " values, expected " << f.components << " x " << count
       << " " << kind << "s = " << expected;
    throw std::runtime_error(os.str());
  }
  for (std::size_t i = 0; i < f.values.size(); ++i)
    if (!std::isfinite(f.values[i])) {
      std::ostringstream os;
      os << where << " value " << i << " (" << kind << " " << i / f.components << ", component "
         << i % f.components << ") is " << f.values[i];
      throw std::runtime_error(os.str());
    }

  // A 2-vector gets z = 0, since ParaView only treats 3-component arrays as vectors (glyphs, warp).
  const int out_components = f.components == 2 ? 3 : f.components;
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(f.name.c_str());
  array->SetNumberOfComponents(out_components);
  array->SetNumberOfTuples(count);
  for (vtkIdType t = 0; t < count; ++t)
    for (int k = 0; k < out_components; ++k)
      array->SetTypedComponent(t, k, k < f.components ? f.values[t * f.components + k] : 0.0);
  return array;
}

// Converts and attaches every field; all fields are checked before anything is written.
void add_fields(vtkFieldData* target, const std::vector<Field>& fields, vtkIdType count, const char* kind,
                const std::string& path) {
  std::set<std::string> names;
  for (const Field& f : fields) {
    // VTK would accept two arrays of the same name, but a reader looks arrays up by name.
    if (!names.insert(f.name).second)
      throw std::runtime_error(path + ": two " + kind + " fields are named '" + f.name + "'");
    target->AddArray(make_array(f, count, kind, path));
  }
}

void write_grid(const std::string& path, vtkUnstructuredGrid* grid) {
  vtkNew<ErrorCatcher> errors;
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  writer->SetFileName(path.c_str());
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();  // VTK's default, stated so that it stays binary
  writer->EncodeAppendedDataOff();  // raw bytes rather than base64: a quarter smaller, faster
  // LZ4 rather than the default zlib: a frame of 40k triangles writes in a few ms instead of ~0.1 s,
  // for files about 1.5x larger; ParaView (and VTK >= 8) reads it.
  writer->SetCompressorTypeToLZ4();
  if (writer->Write() != 1 || errors->seen)
    throw std::runtime_error(path + ": cannot write the file" + because(*errors));
}

}  // namespace

TriMesh read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".vtu" && ext != ".vtk")
    throw InputError(path + ": unknown mesh file extension '" + ext +
                     "' (expected .vtu for VTK XML or .vtk for legacy VTK)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": mesh file not found (or not a regular file)");

  vtkNew<ErrorCatcher> errors;
  TriMesh mesh;
  if (ext == ".vtu") {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    // The XML parser and the pipeline executive report on their own, so they are observed too.
    reader->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->SetParserErrorObserver(errors);
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    // CanReadFile checks the XML header for an UnstructuredGrid, so a .vtp or a text file
    // is named as such rather than failing somewhere inside the parser.
    if (!reader->CanReadFile(path.c_str()))
      throw InputError(path + ": not a VTK XML UnstructuredGrid file");
    check_xml_components(path);
    reader->SetFileName(path.c_str());
    update(reader, *errors, path);
    if (errors->seen || reader->GetErrorCode() != 0 || !reader->GetOutput())
      throw InputError(path + ": cannot read the mesh" + because(*errors));
    mesh = to_tri_mesh(reader->GetOutput(), path);
  } else {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->SetFileName(path.c_str());
    if (!reader->IsFileUnstructuredGrid())
      throw InputError(path + ": not a legacy VTK UNSTRUCTURED_GRID file" + because(*errors));
    check_legacy_mesh_file(path);
    update(reader, *errors, path);
    if (errors->seen || reader->GetErrorCode() != 0 || !reader->GetOutput())
      throw InputError(path + ": cannot read the mesh" + because(*errors));
    mesh = to_tri_mesh(reader->GetOutput(), path);
  }
  check_mesh(mesh, path);
  return mesh;
}

void write_mesh(const std::string& path, const TriMesh& mesh) { write_vtu(path, mesh.xy, mesh.tri, {}, {}); }

namespace {

// Cells of K points each, of one VTK type; `what` names a cell in messages ("triangle", "line").
template <std::size_t K>
void write_cells(const std::string& path, const std::vector<double>& xy, const std::vector<std::array<int, K>>& cells_in,
                 int vtk_type, const char* what, const std::vector<Field>& point_data,
                 const std::vector<Field>& cell_data) {
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points(xy, path));
  const vtkIdType num_points = grid->GetNumberOfPoints();

  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(cells_in.size()), K * static_cast<vtkIdType>(cells_in.size()));
  for (std::size_t e = 0; e < cells_in.size(); ++e) {
    vtkIdType ids[K];
    for (std::size_t k = 0; k < K; ++k) {
      ids[k] = cells_in[e][k];
      // An index out of range would make a file that ParaView reads as garbage or crashes on.
      if (ids[k] < 0 || ids[k] >= num_points)
        throw std::runtime_error(path + ": " + what + " " + std::to_string(e) + " names node " +
                                 std::to_string(ids[k]) + ", but there are " + std::to_string(num_points) +
                                 " nodes");
    }
    cells->InsertNextCell(static_cast<vtkIdType>(K), ids);
  }
  grid->SetCells(vtk_type, cells);

  add_fields(grid->GetPointData(), point_data, num_points, "point", path);
  add_fields(grid->GetCellData(), cell_data, static_cast<vtkIdType>(cells_in.size()), "cell", path);
  write_grid(path, grid);
}

}  // namespace

void write_vtu(const std::string& path, const std::vector<double>& xy,
               const std::vector<std::array<int, 3>>& tri, const std::vector<Field>& point_data,
               const std::vector<Field>& cell_data) {
  write_cells(path, xy, tri, VTK_TRIANGLE, "triangle", point_data, cell_data);
}

void write_vtu_lines(const std::string& path, const std::vector<double>& xy,
                     const std::vector<std::array<int, 2>>& lines, const std::vector<Field>& point_data,
                     const std::vector<Field>& cell_data) {
  write_cells(path, xy, lines, VTK_LINE, "line", point_data, cell_data);
}

void write_vtu_points(const std::string& path, const std::vector<double>& xy,
                      const std::vector<Field>& point_data) {
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points(xy, path));
  const vtkIdType num_points = grid->GetNumberOfPoints();

  // ParaView draws points only through cells, so every particle gets a VTK_VERTEX of its own.
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(num_points, num_points);
  for (vtkIdType i = 0; i < num_points; ++i) cells->InsertNextCell(1, &i);
  grid->SetCells(VTK_VERTEX, cells);

  add_fields(grid->GetPointData(), point_data, num_points, "point", path);
  write_grid(path, grid);
}

// ---- .pvd series ----

namespace {

std::string xml_attribute(const std::string& s) {
  std::string out;
  for (const char c : s) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  return out;
}

// Shortest text that reads back as the same double, so times in the series are exact.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

PvdSeries::PvdSeries(std::string path) : path_(std::move(path)) {}

void PvdSeries::add(double time, const std::string& relative_file, int part) {
  if (!std::isfinite(time))
    throw std::runtime_error(path_ + ": frame '" + relative_file + "' has a non-finite time");
  entries_.push_back({time, relative_file, part});
}

void PvdSeries::write() const {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const Entry& e : entries_)
    xml << "    <DataSet timestep=\"" << shortest(e.time) << "\" part=\"" << e.part << "\" file=\""
        << xml_attribute(e.file) << "\"/>\n";
  xml << "  </Collection>\n"
      << "</VTKFile>\n";

  // Write beside the target and rename over it: a rename is atomic, so a run killed mid-write
  // leaves the previous complete series rather than a truncated one.
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << xml.str();
    out.close();
    if (!out) throw std::runtime_error(path_ + ": cannot write the series (via " + tmp + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot replace the series: " + ec.message());
}

}  // namespace cdem
