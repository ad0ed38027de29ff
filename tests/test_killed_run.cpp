// A case run killed with SIGKILL keeps what it computed (issue 17 item 6, docs/output.md): its
// monitors.csv holds every sample taken up to its last frame, and each .pvd is valid XML that lists
// only frames VTK reads whole. The run is a copy of case B's scene (blocks) with frames and samples
// far denser than the scene's, so that a few frames come within a fraction of a second of its 20 s
// of simulated time; it is killed as soon as its series lists 5 frames.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cdem/fem/params.hpp"
#include "frame_reading.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

int listed_frames(const fs::path& pvd) {
  std::ifstream in(pvd);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int n = 0;
  for (auto at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) ++n;
  return n;
}

}  // namespace

TEST(KilledRun, KeepsMonitorRowsAndAValidSeries) {
  const fs::path out = fs::temp_directory_path() / ("cdem_killed_" + std::to_string(getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  nlohmann::json j = cdem::read_json_file(std::string(CDEM_SOURCE_DIR) + "/scenes/gravity_column.json");
  const int frames = 2000, samples = 4000;
  j["output"]["frames"] = frames;
  j["monitors"]["samples"] = samples;
  j["time"]["equilibrium_ratio"] = 0;  // runs the whole 20 s: it cannot end before it is killed
  const double t_end = j["time"]["t_end"].get<double>(), sample_dt = t_end / samples;
  const fs::path scene = out / "scene.json";
  std::ofstream(scene) << j.dump(1);

  const std::string cmd = "exec " + std::string(CDEM_APPS_DIR) + "/gravity_column --scene " + scene.string() +
                          " --out " + out.string() + " > " + (out / "log").string() + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const auto start = std::chrono::steady_clock::now();
  while (listed_frames(out / "blocks.pvd") < 5) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL() << "the run ended before its 5th frame (log in " << out << "/log)";
    if (std::chrono::steady_clock::now() - start > std::chrono::minutes(5)) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      FAIL() << "no 5th frame within 5 minutes";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run was not the one killed";
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the run finished: it was not killed mid-run";

  // The series: valid XML, its frames in time order, each one whole.
  const auto entries = cdem::test::parse_pvd((out / "blocks.pvd").string());
  ASSERT_GE(entries.size(), 5u);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(entries[k].time, entries[k - 1].time);
    }
    const auto g = cdem::test::read_vtu((out / entries[k].file).string());
    ASSERT_TRUE(g) << entries[k].file;
    EXPECT_EQ(g->GetNumberOfCells(), 800) << entries[k].file;  // the scene's 20 x 20 cells, two triangles each
    cdem::test::finite_array(g->GetPointData(), "displacement", 3, entries[k].file);
  }

  // monitors.csv: the header, then at least every sample taken up to the last frame listed (a
  // frame is written after the samples of its step), each row whole.
  std::ifstream csv(out / "monitors.csv");
  ASSERT_TRUE(csv.good()) << "no monitors.csv in " << out;
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const long columns = std::count(line.begin(), line.end(), ',') + 1;
  EXPECT_GT(columns, 1) << line;
  long rows = 0;
  double t_row = -1;
  while (std::getline(csv, line)) {
    if (csv.eof() && line.empty()) break;
    const long c = std::count(line.begin(), line.end(), ',') + 1;
    if (csv.eof() && c != columns) break;  // the row being written when the kill came
    ASSERT_EQ(c, columns) << "row " << rows << ": " << line;
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, t_row) << "row " << rows;
    t_row = t;
    ++rows;
  }
  const double t_frame = entries.back().time;
  // Samples at 0, sample_dt, 2 sample_dt, ... up to t_frame (to within a step of each).
  const long expected = static_cast<long>(std::floor(t_frame / sample_dt + 1e-6)) + 1;
  EXPECT_GE(rows, expected) << "monitors.csv lacks samples taken before the last frame (t = " << t_frame << " s)";
  EXPECT_GE(t_row, t_frame - sample_dt) << "the last row is from before the last frame";
  std::cout << "killed after " << entries.size() << " frames (last t = " << t_frame << " s): monitors.csv holds "
            << rows << " rows to t = " << t_row << " s (" << expected << " samples were due)\n";
  fs::remove_all(out);
}
