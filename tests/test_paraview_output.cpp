// Every case's quick run read back as ParaView reads it (docs/output.md): each .pvd series through
// VTK's XML parser, with its times, and each frame it lists through vtkXMLUnstructuredGridReader,
// with its points, cells and named arrays. The runs take a copy of the case's scene with every
// series on ("output": elements, contacts and springs) and few frames, so the test stays short;
// the last frame is the run's end state, so its counts must equal summary.json's.
#include <gtest/gtest.h>
#include <vtkCellType.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cdem/fem/params.hpp"
#include "frame_reading.hpp"

namespace fs = std::filesystem;
using cdem::test::finite_array;

namespace {

// What the frames of one output folder hold, summed over the series of each kind at the last frame.
struct LastFrame {
  long block_nodes = 0, block_cells = 0, particles = 0, elements = 0, contacts = 0, springs = 0;
  std::set<std::string> kinds;  // blocks, particles, elements, contacts, springs
};

// The kind of a series from its file stem: blocks, particles[_set], elements[_set], contacts[_set],
// springs_<relation>.
std::string kind_of(const std::string& stem) {
  for (const char* k : {"blocks", "particles", "elements", "contacts", "springs"})
    if (stem.rfind(k, 0) == 0) return k;
  return stem;
}

// Checks one frame's points, cells and arrays for its kind; adds its counts to `last` if asked.
void check_frame(const std::string& kind, vtkUnstructuredGrid* g, const std::string& where, LastFrame* last) {
  const long np = g->GetNumberOfPoints(), nc = g->GetNumberOfCells();
  auto cells_are = [&](int type) {
    for (vtkIdType c = 0; c < nc; ++c)
      if (g->GetCellType(c) != type) {
        ADD_FAILURE() << where << ": cell " << c << " has VTK type " << g->GetCellType(c) << ", expected " << type;
        return;
      }
  };
  vtkPointData* pd = g->GetPointData();
  vtkCellData* cd = g->GetCellData();
  if (kind == "blocks") {
    cells_are(VTK_TRIANGLE);
    for (const char* a : {"displacement", "velocity"}) finite_array(pd, a, 3, where);
    for (const char* a : {"sxx", "syy", "sxy", "szz", "mean_stress", "plastic_strain"}) {
      finite_array(pd, a, 1, where);
      finite_array(cd, a, 1, where);
    }
    finite_array(cd, "yield", 1, where);
    if (last) last->block_nodes += np, last->block_cells += nc;
  } else if (kind == "particles") {
    cells_are(VTK_VERTEX);
    EXPECT_EQ(nc, np) << where << ": one vertex cell per particle";
    for (const char* a : {"displacement", "velocity"}) finite_array(pd, a, 3, where);
    for (const char* a : {"radius", "mass", "sxx", "syy", "sxy", "szz", "mean_stress", "plastic_strain", "elements",
                          "overlap_pressure"})
      finite_array(pd, a, 1, where);
    if (last) last->particles += np;
  } else if (kind == "elements") {
    cells_are(VTK_TRIANGLE);
    for (const char* a : {"sxx", "syy", "sxy", "szz", "mean_stress", "host"}) finite_array(cd, a, 1, where);
    vtkDataArray* n = finite_array(cd, "N", 1, where);
    vtkDataArray* w = finite_array(cd, "cover_weight", 1, where);
    vtkDataArray* host = cd->GetArray("host");
    for (vtkIdType c = 0; n && w && host && c < nc; ++c) {
      // docs/method.md 4: N counts the largest clique holding the element, so at least its own 3.
      ASSERT_GE(n->GetComponent(c, 0), 3) << where << " element " << c;
      ASSERT_GT(w->GetComponent(c, 0), 0) << where << " element " << c;
      ASSERT_LE(w->GetComponent(c, 0), 1) << where << " element " << c;
      // The host is one of the element's corners: the triangle is drawn on the particles it joins.
      const vtkIdType h = static_cast<vtkIdType>(host->GetComponent(c, 0));
      vtkIdType npts = 0;
      const vtkIdType* pts = nullptr;
      g->GetCellPoints(c, npts, pts);
      ASSERT_EQ(npts, 3);
      ASSERT_TRUE(pts[0] == h || pts[1] == h || pts[2] == h) << where << " element " << c;
    }
    if (last) last->elements += nc;
  } else if (kind == "contacts") {
    cells_are(VTK_LINE);
    vtkDataArray* listed = finite_array(cd, "listed", 1, where);
    finite_array(cd, "gap", 1, where);
    finite_array(cd, "overlap_force", 1, where);
    for (vtkIdType c = 0; listed && c < nc; ++c) {
      const double v = listed->GetComponent(c, 0);
      ASSERT_TRUE(v == 0 || v == 1) << where << " contact " << c;
    }
    if (last) last->contacts += nc;
  } else if (kind == "springs") {
    cells_are(VTK_LINE);
    EXPECT_EQ(np, 2 * nc) << where << ": two points per spring";
    for (const char* a : {"fn", "fs", "broken", "at_vertex", "d"}) finite_array(cd, a, 1, where);
    finite_array(cd, "force", 3, where);
    if (last) last->springs += nc;
  } else {
    ADD_FAILURE() << where << ": a series of unknown kind '" << kind << "'";
  }
}

// Reads every .pvd of `out` and every frame it lists; the series share their times (one frame is
// written for all at once). Returns the last frame's counts.
LastFrame read_output(const fs::path& out) {
  LastFrame last;
  std::vector<double> times;
  std::string first_series;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() != ".pvd") continue;
    const std::string stem = e.path().stem().string(), kind = kind_of(stem);
    const auto entries = cdem::test::parse_pvd(e.path().string());
    EXPECT_FALSE(entries.empty()) << e.path();
    if (entries.empty()) continue;
    std::vector<double> t;
    for (std::size_t k = 0; k < entries.size(); ++k) {
      EXPECT_TRUE(std::isfinite(entries[k].time)) << e.path() << " entry " << k;
      if (k > 0) {
        EXPECT_GE(entries[k].time, entries[k - 1].time) << e.path() << " entry " << k;
      }
      if (t.empty() || t.back() != entries[k].time) t.push_back(entries[k].time);
    }
    if (first_series.empty()) times = t, first_series = stem;
    EXPECT_EQ(t, times) << stem << " and " << first_series << " list different times";
    const double t_last = entries.back().time;
    for (const auto& en : entries) {
      const fs::path f = out / en.file;
      const auto g = cdem::test::read_vtu(f.string());
      if (!g) continue;
      // blade_soil's series: part 0 the particles, part 1 the blade.
      const std::string k = kind == "blade_soil" ? (en.part == 0 ? "particles" : "blocks") : kind;
      check_frame(k, g, f.string(), en.time == t_last ? &last : nullptr);
      last.kinds.insert(k);
    }
  }
  EXPECT_GE(times.size(), 2u) << out << ": at least the first and the last frame";
  return last;
}

// Runs `app` on a copy of `scene` (from scenes/) with every series on and `frames` frames, from the
// scenes/ folder (so that the scene's relative mesh paths resolve); returns summary.json.
nlohmann::json run_with_all_series(const std::string& app, const std::string& scene, const std::string& args,
                                   const std::string& tag, int frames = 3) {
  const fs::path out = fs::temp_directory_path() / ("cdem_paraview_" + tag);
  fs::remove_all(out);
  fs::create_directories(out);
  nlohmann::json j = cdem::read_json_file(std::string(CDEM_SOURCE_DIR) + "/scenes/" + scene);
  j["output"]["frames"] = frames;
  j["output"]["elements"] = j["output"]["contacts"] = j["output"]["springs"] = true;
  const fs::path copy = out.string() + "_scene.json";
  std::ofstream(copy) << j.dump(1);
  const std::string cmd = "cd " + std::string(CDEM_SOURCE_DIR) + "/scenes && " + CDEM_APPS_DIR + "/" + app +
                          " --scene " + copy.string() + " --out " + out.string() + " " + args + " > " +
                          out.string() + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << " (log in " << out.string() << ".log)";
  std::ifstream in(out / "summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json from " << cmd;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json::object();
}

long count(const nlohmann::json& s, const char* key) { return s.at(key).get<long>(); }

}  // namespace

// Case A, blocks: one series, the last frame the whole mesh.
TEST(ParaViewOutput, WaveBarBlocks) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_wave_bar";
  const auto s = run_with_all_series("wave_bar", "wave_bar.json", "--quick", "wave_bar");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"blocks"}));
  EXPECT_EQ(f.block_nodes, count(s, "nodes"));
  EXPECT_EQ(f.block_cells, count(s, "elements"));
}

// Case B as a particle model: particles, their elements and their contact network; under the
// clique rule an element's cover weight is 1/N exactly.
TEST(ParaViewOutput, GravityColumnParticleModel) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_gravity_column";
  const auto s = run_with_all_series("gravity_column", "gravity_column.json", "--quick --model regular", "gravity_column");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"particles", "elements", "contacts"}));
  EXPECT_EQ(f.particles, count(s, "particles"));
  EXPECT_EQ(f.elements, count(s, "elements"));
  EXPECT_EQ(f.contacts, count(s, "contacts"));
  EXPECT_GT(f.elements, 0);
  const auto g = cdem::test::read_vtu((out / "elements_00003.vtu").string());
  ASSERT_TRUE(g);
  vtkDataArray* n = g->GetCellData()->GetArray("N");
  vtkDataArray* w = g->GetCellData()->GetArray("cover_weight");
  ASSERT_TRUE(n && w);
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) ASSERT_DOUBLE_EQ(w->GetComponent(c, 0) * n->GetComponent(c, 0), 1.0);
}

// Case C, blocks.
TEST(ParaViewOutput, UniaxialCompressionBlocks) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_uniaxial";
  const auto s = run_with_all_series("uniaxial_compression", "uniaxial_compression.json", "--quick", "uniaxial");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"blocks"}));
  EXPECT_EQ(f.block_cells, count(s, "elements"));
}

// Case D: the blade, the soil's particles, elements and contacts, and the soil-blade springs.
TEST(ParaViewOutput, BladeSoil) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_blade_soil";
  const auto s = run_with_all_series("blade_soil", "blade_soil.json", "--quick --blade rigid --density-scale 100",
                                     "blade_soil");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"blocks", "particles", "elements", "contacts", "springs"}));
  EXPECT_EQ(f.particles, count(s, "particles"));
  EXPECT_EQ(f.block_nodes, count(s, "nodes"));
  EXPECT_EQ(f.block_cells + f.elements, count(s, "elements"));
  EXPECT_EQ(f.springs, count(s, "point_edge_contacts"));
}

// Case E: the charge's particles, elements and contacts.
TEST(ParaViewOutput, ContactBurst) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_contact_burst";
  const auto s = run_with_all_series("contact_burst", "contact_burst_quick.json", "--quick", "contact_burst");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"particles", "elements", "contacts"}));
  EXPECT_EQ(f.particles, count(s, "particles"));
  EXPECT_EQ(f.elements, count(s, "elements"));
  EXPECT_EQ(f.contacts, count(s, "contacts"));
}

// Case F: blocks, the water's particles, elements and contacts, and the springs of every contact
// relation; the springs drawn are the live point-edge contacts of summary.json.
TEST(ParaViewOutput, WaterBlocksWithSprings) {
  const fs::path out = fs::temp_directory_path() / "cdem_paraview_water_blocks";
  const auto s = run_with_all_series("water_blocks", "water_two_columns.json", "--quick --weakly-compressible",
                                     "water_blocks");
  const LastFrame f = read_output(out);
  EXPECT_EQ(f.kinds, (std::set<std::string>{"blocks", "particles", "elements", "contacts", "springs"}));
  EXPECT_EQ(f.particles, count(s, "particles"));
  EXPECT_EQ(f.block_cells + f.elements, count(s, "elements"));
  EXPECT_EQ(f.springs, count(s, "point_edge_contacts"));
  EXPECT_GT(f.springs, 100);  // water on the floor and walls, blocks on blocks
}
