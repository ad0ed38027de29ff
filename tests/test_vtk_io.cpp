// Tests for vtk_io: files are written and read back with VTK's own classes, so what is checked
// is what ParaView (which uses the same readers) would see.
#include "cdem/fem/vtk_io.hpp"

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>  // getpid, to keep parallel test runs apart

#include "cdem/fem/errors.hpp"
#include "cdem/fem/mesh.hpp"
#include "frame_reading.hpp"

namespace fs = std::filesystem;
using cdem::Field;
using cdem::TriMesh;

namespace {

// Each test gets a fresh directory, removed afterwards, so tests cannot see each other's files.
class VtkIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cdem_vtk_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// A cell for write_with_vtk: its VTK type and point ids.
struct Cell {
  int type;
  std::vector<vtkIdType> ids;
};

// Builds a grid with VTK directly (not through vtk_io), so that reading is tested against files
// vtk_io did not write, including ones it would refuse to write.
vtkSmartPointer<vtkUnstructuredGrid> make_grid(const std::vector<double>& xy, const std::vector<Cell>& cells) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (std::size_t i = 0; i < xy.size() / 2; ++i) points->InsertNextPoint(xy[2 * i], xy[2 * i + 1], 0.0);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  for (const Cell& c : cells) grid->InsertNextCell(c.type, static_cast<vtkIdType>(c.ids.size()), c.ids.data());
  return grid;
}

std::vector<Cell> triangles(const TriMesh& m) {
  std::vector<Cell> cells;
  for (const auto& t : m.tri) cells.push_back({VTK_TRIANGLE, {t[0], t[1], t[2]}});
  return cells;
}

void write_xml_with_vtk(const std::string& path, vtkUnstructuredGrid* grid) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  ASSERT_EQ(w->Write(), 1) << path;
}

void write_legacy_with_vtk(const std::string& path, vtkUnstructuredGrid* grid, bool binary) {
  vtkNew<vtkUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  if (binary) w->SetFileTypeToBinary();
  else w->SetFileTypeToASCII();
  ASSERT_EQ(w->Write(), 1) << path;
}

vtkSmartPointer<vtkUnstructuredGrid> read_with_vtk(const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(path.c_str());
  r->Update();
  EXPECT_EQ(r->GetErrorCode(), 0u) << path;
  return r->GetOutput();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The message of the exception `f` throws as type E, or a test failure if it throws nothing.
template <class E>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return {};
}

void expect_same_mesh(const TriMesh& got, const TriMesh& want) {
  EXPECT_EQ(got.xy, want.xy);  // exact: binary Float64 must not round anything
  ASSERT_EQ(got.tri.size(), want.tri.size());
  for (std::size_t e = 0; e < want.tri.size(); ++e) EXPECT_EQ(got.tri[e], want.tri[e]) << "element " << e;
}

// ---- reading meshes ----

TEST_F(VtkIo, WriteMeshThenReadMeshRoundTripsExactly) {
  for (auto pattern : {cdem::MeshPattern::regular, cdem::MeshPattern::alternating, cdem::MeshPattern::cross}) {
    // Offsets and lengths that are not binary fractions, so any float rounding would show.
    const TriMesh mesh = cdem::rectangle_mesh(0.1, -0.3, 1.7, 0.9, 5, 3, pattern);
    const std::string path = file("mesh_" + std::to_string(static_cast<int>(pattern)) + ".vtu");
    cdem::write_mesh(path, mesh);
    expect_same_mesh(cdem::read_mesh(path), mesh);
  }
}

TEST_F(VtkIo, ReadsLegacyVtkWrittenByVtk) {
  // A 0.5 spacing is exact even in the legacy ASCII format's decimal text.
  const TriMesh mesh = cdem::rectangle_mesh(0.0, 0.0, 2.0, 1.0, 4, 2, cdem::MeshPattern::alternating);
  for (bool binary : {false, true}) {
    const std::string path = file(binary ? "legacy_binary.vtk" : "legacy_ascii.vtk");
    write_legacy_with_vtk(path, make_grid(mesh.xy, triangles(mesh)), binary);
    SCOPED_TRACE(path);
    expect_same_mesh(cdem::read_mesh(path), mesh);
  }
}

TEST_F(VtkIo, RejectsInvertedTriangleNamingFileAndElement) {
  TriMesh mesh = cdem::rectangle_mesh(0.0, 0.0, 1.0, 1.0, 3, 2, cdem::MeshPattern::regular);
  std::swap(mesh.tri[3][1], mesh.tri[3][2]);  // element 3 becomes clockwise
  for (const char* name : {"inverted.vtu", "inverted.vtk"}) {
    const std::string path = file(name);
    if (fs::path(path).extension() == ".vtu") write_xml_with_vtk(path, make_grid(mesh.xy, triangles(mesh)));
    else write_legacy_with_vtk(path, make_grid(mesh.xy, triangles(mesh)), true);
    const std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("element 3 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("inverted"), std::string::npos) << msg;
  }
}

TEST_F(VtkIo, RejectsQuadCellNamingTheCell) {
  // Two triangles, then a quad as cell 2.
  const std::vector<double> xy = {0, 0, 1, 0, 1, 1, 0, 1, 2, 0, 2, 1};
  const std::vector<Cell> cells = {
      {VTK_TRIANGLE, {0, 1, 2}}, {VTK_TRIANGLE, {0, 2, 3}}, {VTK_QUAD, {1, 4, 5, 2}}};
  const std::string path = file("quad.vtu");
  write_xml_with_vtk(path, make_grid(xy, cells));
  const std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("cell 2 "), std::string::npos) << msg;
  EXPECT_NE(msg.find("vtkQuad"), std::string::npos) << msg;
}

// Mesh generators write boundary lines and corner vertices as cells too: they are skipped, and
// the triangles keep their file order.
TEST_F(VtkIo, SkipsLineAndVertexCells) {
  const std::vector<double> xy = {0, 0, 1, 0, 1, 1, 0, 1};
  const std::vector<Cell> cells = {{VTK_VERTEX, {0}}, {VTK_LINE, {0, 1}}, {VTK_TRIANGLE, {0, 1, 2}},
                                   {VTK_LINE, {1, 2}}, {VTK_TRIANGLE, {0, 2, 3}}};
  const std::string path = file("with_lines.vtu");
  write_xml_with_vtk(path, make_grid(xy, cells));
  const cdem::TriMesh m = cdem::read_mesh(path);
  ASSERT_EQ(m.num_elements(), 2);
  EXPECT_EQ(m.tri[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m.tri[1], (std::array<int, 3>{0, 2, 3}));
}

TEST_F(VtkIo, RejectsMissingUnknownAndUnreadableFilesNamingThePath) {
  const std::string missing = file("no_such_mesh.vtu");
  std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;

  const std::string unknown = file("mesh.msh");
  std::ofstream(unknown) << "$MeshFormat\n";
  msg = message_of<cdem::InputError>([&] { cdem::read_mesh(unknown); });
  EXPECT_NE(msg.find(unknown), std::string::npos) << msg;
  EXPECT_NE(msg.find(".msh"), std::string::npos) << msg;

  // Garbage under both extensions, and a valid .vtu cut in half: VTK must not get past them.
  const std::string garbage_vtu = file("garbage.vtu"), garbage_vtk = file("garbage.vtk");
  std::ofstream(garbage_vtu) << "this is not XML\n";
  std::ofstream(garbage_vtk) << "# vtk DataFile Version 3.0\nnonsense\n";
  const std::string truncated = file("truncated.vtu");
  {
    cdem::write_mesh(truncated, cdem::rectangle_mesh(0, 0, 1, 1, 4, 4, cdem::MeshPattern::regular));
    const std::string whole = slurp(truncated);
    std::ofstream(truncated, std::ios::binary | std::ios::trunc) << whole.substr(0, whole.size() / 2);
  }
  for (const std::string& path : {garbage_vtu, garbage_vtk, truncated}) {
    msg = message_of<cdem::InputError>([&] { cdem::read_mesh(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
}

// A legacy file with a FIELD section in its dataset is refused before VTK reads it: VTK 9.1's
// reader calls Delete on the field data it failed to read, a null pointer, and crashed the process
// (the mesh fuzz campaign; fuzz/regressions/mesh/legacy_bad_field_crashes_vtk.vtk). A FIELD
// keyword in the title line or inside POINT_DATA is no dataset FIELD section.
TEST_F(VtkIo, RefusesLegacyDatasetFieldNamingThePath) {
  const std::string crash = file("bad_field.vtk");
  std::ofstream(crash) << "# vtk DataFile Version 4.0\ntwo triangles\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                          "fieldS 9 double 0\n0 2 3\nCELL_TYPES 2\n5\n5\n";
  std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(crash); });
  EXPECT_NE(msg.find(crash), std::string::npos) << msg;
  EXPECT_NE(msg.find("FIELD"), std::string::npos) << msg;

  const std::string title = file("field_in_title.vtk");
  std::ofstream(title) << "# vtk DataFile Version 3.0\nFIELD in the title\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                          "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n"
                          "POINT_DATA 3\nFIELD FieldData 1\nt 1 3 double\n0 1 2\n";
  EXPECT_EQ(cdem::read_mesh(title).num_elements(), 1);
}

// Legacy files whose counts VTK 9.1's reader trusts are refused before it reads them: CELLS whose
// cell sizes do not add up to its size (VTK read "CELLS 2 0" into an empty buffer, and copied past
// the end of a short one), CELL_TYPES counting other cells than CELLS, and counts the file is too
// short to hold (VTK allocated 3.3 GB for one). The mesh fuzz campaign crashed VTK on each
// (fuzz/regressions/mesh/legacy_*.vtk). The same mesh, well formed, reads.
TEST_F(VtkIo, RefusesLegacyCountsVtkWouldTrust) {
  const std::string head = "# vtk DataFile Version 3.0\ntwo triangles\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                           "POINTS 4 double\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"CELLS 2 0\n3 0 1 2\n3 0 2 3\nCELL_TYPES 2\n5\n5\n", "CELLS"},
      {"CELLS 2 8\n3 0 1 2\n7 0 2 3\nCELL_TYPES 2\n5\n5\n", "cell 1 of CELLS"},
      {"CELLS 2 8\n3 0 1 2\n3 0 2\nCELL_TYPES 2\n5\n5\n", "fewer than its 8"},
      {"CELLS 2 8\n3 0 1 2\n3 0 2 3\nCELL_TYPES 3\n5\n5\n5\n", "CELL_TYPES counts 3 cells, CELLS 2"},
      {"CELL_TYPES 366836529126930237\n5\n", "366836529126930237"},
      // Read as VTK reads an int, "-0.3" is a size of 0 (a later campaign's input).
      {"CELLS 2 -0.3\n3 0 1 2\n3 0 2 3\nCELL_TYPES 2\n5\n5\n", "cell 0 of CELLS does not fit in its 0"},
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const std::string path = file("bad_" + std::to_string(k) + ".vtk");
    std::ofstream(path) << head << bad[k].first;
    const std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(bad[k].second), std::string::npos) << msg;
  }
  const std::string good = file("good.vtk");
  std::ofstream(good) << head << "CELLS 2 8\n3 0 1 2\n3 0 2 3\nCELL_TYPES 2\n5\n5\n";
  EXPECT_EQ(cdem::read_mesh(good).num_elements(), 2);
}

// A .vtu array declaring an absurd NumberOfComponents is refused before VTK's reader walks every
// component's name (it held it for minutes; fuzz/regressions/mesh/xml_components_hang.vtu); a
// plausible count is left to VTK.
TEST_F(VtkIo, RefusesAbsurdComponentCount) {
  const std::string path = file("components.vtu");
  cdem::write_mesh(path, cdem::rectangle_mesh(0, 0, 1, 1, 1, 1, cdem::MeshPattern::regular));
  std::string text = slurp(path);
  const std::string three = "NumberOfComponents=\"3\"";
  ASSERT_NE(text.find(three), std::string::npos);
  EXPECT_EQ(cdem::read_mesh(path).num_elements(), 2);
  text.replace(text.find(three), three.size(), "NumberOfComponents=\" 33333333333333333333333\"");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  const std::string msg = message_of<cdem::InputError>([&] { cdem::read_mesh(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("NumberOfComponents"), std::string::npos) << msg;
}

// ---- writing frames ----

TEST_F(VtkIo, WriteVtuFieldsReadBackWithVtk) {
  const TriMesh mesh = cdem::rectangle_mesh(0.0, 0.0, 2.0, 1.0, 2, 1, cdem::MeshPattern::regular);
  const int n = mesh.num_nodes(), ne = mesh.num_elements();
  Field temperature{"temperature", 1, {}}, velocity{"velocity", 2, {}};
  Field damage{"damage", 1, {}}, stress{"stress (xx yy xy)", 3, {}};  // a name with spaces stays as given
  for (int i = 0; i < n; ++i) {
    temperature.values.push_back(1.0 / 3.0 + i);
    velocity.values.push_back(0.1 * i);
    velocity.values.push_back(-0.7 * i - 1e-300);
  }
  for (int e = 0; e < ne; ++e) {
    damage.values.push_back(e / 7.0);
    for (int k = 0; k < 3; ++k) stress.values.push_back(1e9 * (e + 1) + k);
  }
  const std::string path = file("frame.vtu");
  cdem::write_vtu(path, mesh.xy, mesh.tri, {temperature, velocity}, {damage, stress});

  // Appended binary data, not ASCII or base64 text.
  const std::string text = slurp(path);
  EXPECT_NE(text.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(text.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_EQ(text.find("format=\"ascii\""), std::string::npos);

  auto grid = read_with_vtk(path);
  ASSERT_EQ(grid->GetNumberOfPoints(), n);
  ASSERT_EQ(grid->GetNumberOfCells(), ne);
  for (int i = 0; i < n; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    EXPECT_EQ(p[0], mesh.xy[2 * i]);
    EXPECT_EQ(p[1], mesh.xy[2 * i + 1]);
    EXPECT_EQ(p[2], 0.0);
  }
  for (int e = 0; e < ne; ++e) {
    EXPECT_EQ(grid->GetCellType(e), VTK_TRIANGLE);
    vtkIdType npts;
    const vtkIdType* pts;
    grid->GetCellPoints(e, npts, pts);
    ASSERT_EQ(npts, 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(pts[k], mesh.tri[e][k]);
  }

  // Exactly the given arrays, by their exact names, with a 2-vector padded to 3 components.
  auto* pd = grid->GetPointData();
  auto* cd = grid->GetCellData();
  ASSERT_EQ(pd->GetNumberOfArrays(), 2);
  ASSERT_EQ(cd->GetNumberOfArrays(), 2);
  auto check = [](vtkDataArray* a, const Field& f, int want_components, vtkIdType count) {
    ASSERT_NE(a, nullptr) << f.name;
    EXPECT_EQ(a->GetNumberOfComponents(), want_components) << f.name;
    ASSERT_EQ(a->GetNumberOfTuples(), count) << f.name;
    for (vtkIdType t = 0; t < count; ++t)
      for (int k = 0; k < want_components; ++k)
        EXPECT_EQ(a->GetComponent(t, k), k < f.components ? f.values[t * f.components + k] : 0.0)
            << f.name << " tuple " << t << " component " << k;
  };
  check(pd->GetArray("temperature"), temperature, 1, n);
  check(pd->GetArray("velocity"), velocity, 3, n);
  check(cd->GetArray("damage"), damage, 1, ne);
  check(cd->GetArray("stress (xx yy xy)"), stress, 3, ne);
}

TEST_F(VtkIo, WriteVtuRejectsBadFieldsNamingThemAndWritesNothing) {
  const TriMesh mesh = cdem::rectangle_mesh(0.0, 0.0, 1.0, 1.0, 1, 1, cdem::MeshPattern::regular);
  const std::string path = file("bad.vtu");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  // NaN in point 2's y component: value index 5.
  Field velocity{"velocity", 2, {0, 0, 1, 1, 2, nan, 3, 3}};
  std::string msg = message_of<std::runtime_error>([&] { cdem::write_vtu(path, mesh.xy, mesh.tri, {velocity}, {}); });
  EXPECT_NE(msg.find("'velocity'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("value 5 "), std::string::npos) << msg;
  EXPECT_NE(msg.find("point 2, component 1"), std::string::npos) << msg;

  Field pressure{"pressure", 1, {0.0, inf}};
  msg = message_of<std::runtime_error>([&] { cdem::write_vtu(path, mesh.xy, mesh.tri, {}, {pressure}); });
  EXPECT_NE(msg.find("'pressure'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("value 1 "), std::string::npos) << msg;

  Field short_field{"mass", 1, {1, 2, 3}};  // 4 nodes
  msg = message_of<std::runtime_error>([&] { cdem::write_vtu(path, mesh.xy, mesh.tri, {short_field}, {}); });
  EXPECT_NE(msg.find("'mass'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 3 values"), std::string::npos) << msg;

  Field twice{"mass", 1, {1, 2, 3, 4}};
  msg = message_of<std::runtime_error>([&] { cdem::write_vtu(path, mesh.xy, mesh.tri, {twice, twice}, {}); });
  EXPECT_NE(msg.find("'mass'"), std::string::npos) << msg;

  std::vector<double> xy = mesh.xy;
  xy[3] = nan;
  msg = message_of<std::runtime_error>([&] { cdem::write_vtu(path, xy, mesh.tri, {}, {}); });
  EXPECT_NE(msg.find("point 1 "), std::string::npos) << msg;

  // Every check runs before the writer, so no half-valid file is left behind.
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(VtkIo, WriteVtuPointsReadsBackAsVertices) {
  const int n = 7;
  std::vector<double> xy;
  Field radius{"radius", 1, {}}, velocity{"velocity", 2, {}};
  for (int i = 0; i < n; ++i) {
    xy.push_back(0.3 * i);
    xy.push_back(std::sin(i));
    radius.values.push_back(0.01 * (i + 1));
    velocity.values.push_back(i);
    velocity.values.push_back(-i);
  }
  const std::string path = file("particles.vtu");
  cdem::write_vtu_points(path, xy, {radius, velocity});

  auto grid = read_with_vtk(path);
  ASSERT_EQ(grid->GetNumberOfPoints(), n);
  ASSERT_EQ(grid->GetNumberOfCells(), n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(grid->GetCellType(i), VTK_VERTEX);
  auto* r = grid->GetPointData()->GetArray("radius");
  ASSERT_NE(r, nullptr);
  for (int i = 0; i < n; ++i) EXPECT_EQ(r->GetComponent(i, 0), radius.values[i]);
  auto* v = grid->GetPointData()->GetArray("velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->GetNumberOfComponents(), 3);

  radius.values[4] = std::numeric_limits<double>::quiet_NaN();
  const std::string msg =
      message_of<std::runtime_error>([&] { cdem::write_vtu_points(file("bad_particles.vtu"), xy, {radius}); });
  EXPECT_NE(msg.find("'radius'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("value 4 "), std::string::npos) << msg;
}

// ---- .pvd series ----

using cdem::test::parse_pvd;

TEST_F(VtkIo, PvdSeriesListsFramesAndTimesAfterEachWrite) {
  const std::string path = file("run.pvd");
  cdem::PvdSeries series(path);
  series.add(0.0, "frames/frame_0000.vtu");
  series.write();  // as after the first frame of a run
  auto entries = parse_pvd(path);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].file, "frames/frame_0000.vtu");

  series.add(0.1, "frames/frame_0001.vtu");
  series.add(2.5e-3 / 3, "frames/p&q_0002.vtu", 1);  // '&' must be escaped to stay valid XML
  series.write();
  entries = parse_pvd(path);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].time, 0.0);
  EXPECT_EQ(entries[1].time, 0.1);  // exact: times are written with round-trip precision
  EXPECT_EQ(entries[2].time, 2.5e-3 / 3);
  EXPECT_EQ(entries[1].file, "frames/frame_0001.vtu");
  EXPECT_EQ(entries[2].file, "frames/p&q_0002.vtu");
  EXPECT_EQ(entries[0].part, 0);
  EXPECT_EQ(entries[2].part, 1);
  EXPECT_FALSE(fs::exists(path + ".tmp"));  // the temporary was renamed into place
}

}  // namespace
