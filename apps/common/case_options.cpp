#include "case_options.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cdem/fem/errors.hpp"

namespace fs = std::filesystem;

namespace cdem {

std::string data_dir() {
  if (const char* d = std::getenv("CDEM_DATA_DIR"); d && *d) return d;
  auto holds = [](const fs::path& p) { return fs::is_directory(p / "scenes") && fs::is_directory(p / "scripts"); };
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path p = exe.parent_path(); !p.empty(); p = p.parent_path()) {
      if (holds(p)) return p.string();
      if (holds(p / "share" / "cdem")) return (p / "share" / "cdem").string();
      if (p == p.root_path()) break;
    }
  return ".";
}

CLI::Validator integer_in(int lo, int hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& v) {
        char* end = nullptr;
        const long x = std::strtol(v.c_str(), &end, 10);
        return v.empty() || *end || x < lo || x > hi ? "must be an integer in " + range + ", got '" + v + "'" : std::string();
      },
      range);
}

CLI::Validator number_in(const Range& r) {
  return CLI::Validator(
      [=](std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        return v.empty() || *end || !r.contains(x) ? "must be a number " + r.str() + ", got '" + v + "'" : std::string();
      },
      r.str());
}

CLI::Validator one_of(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  return CLI::Validator(
      [=](std::string& v) {
        for (const auto& a : allowed)
          if (v == a) return std::string();
        return "must be one of " + list + ", got '" + v + "'";
      },
      list);
}

CaseCommandLine::CaseCommandLine(const std::string& name, const std::string& default_scene) : app_("", name) {
  o_.name = name;
  o_.out = "out/" + name;
  const std::string scene = "scenes/" + (default_scene.empty() ? name : default_scene) + ".json";
  o_.scene = data_dir() + "/" + scene;
  // The common options, one line each (the value's checks name the option and the value).
  app_.add_option("--out", o_.out, "output folder (default out/" + name + ")");
  app_.add_option("--scene", o_.scene, "scene file (default " + scene + ")");
  app_.add_option("--model", o_.model, "fem (blocks), or a PCMM particle model of the scene's \"models\"");
  app_.add_option("--level", o_.level, "refinement: each level halves the cell size (default 0)")->check(integer_in(0, 8));
  app_.add_option("--threads", o_.threads, "OpenMP threads")->check(integer_in(1, 1024));
  app_.add_option("--t-end", o_.t_end, "stop at T (s) instead of the scene's time.t_end")->check(number_in(Range::positive()));
  app_.add_option("--checkpoint-every", o_.checkpoint_every,
                  "write DIR/checkpoint_<step>.h5 every N steps (the last two are kept)")->check(integer_in(1, 2000000000));
  app_.add_option("--restart", o_.restart, "continue a run of the same scene from a checkpoint");
  app_.add_flag("--quick", o_.quick, "a short run (the scene's time.quick_t_end), for CI");
  app_.add_flag("--validate", o_.validate, "check a particle model's elements with CGAL at the start and the end");
  app_.allow_extras();  // so that an unknown option is named below, with the value it came with
}

CaseOptions CaseCommandLine::parse(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::exit(app_.exit(e));
  } catch (const CLI::ArgumentMismatch& e) {
    throw InputError(std::string("option ") + e.what() + ": it needs a value (see --help)");
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("option ") + e.what() + " (see --help)");
  }
  if (!app_.remaining().empty()) throw InputError("unknown option '" + app_.remaining().front() + "' (see --help)");
  return o_;
}

CaseOptions parse_case_options(const std::string& name, int argc, char** argv, const std::string& default_scene) {
  return CaseCommandLine(name, default_scene).parse(argc, argv);
}

}  // namespace cdem
