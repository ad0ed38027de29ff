// cdem_run: the generic scene runner. Runs any scene file and writes VTK frames, monitors.csv,
// profile.csv and summary.json; computes no reference errors (the case executables do).
//
// Sample runs:
//   cdem_run --scene scenes/wave_bar.json --out out/run
//   cdem_run --scene my_scene.json --level 1 --threads 2
#include "case.hpp"

int main(int argc, char** argv) {
  return cdem::case_main([&] {
    cdem::CaseRun run(cdem::parse_case_options("cdem_run", argc, argv, "gravity_column"));
    run.run();
    run.finish();
  });
}
