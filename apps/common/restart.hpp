#pragma once
// What a case run needs to survive: checkpoint files in its output folder, and SIGINT or SIGTERM
// turned into a last checkpoint and an orderly stop (docs/design.md "Checkpoints").
#include <atomic>
#include <stdexcept>
#include <string>

#include "cdem/fem/checkpoint.hpp"

namespace cdem {

// 0, or the signal (SIGINT, SIGTERM) that asked the run to stop, once catch_interrupts() is on.
std::atomic<int>& interrupt_signal();
// From now on the first SIGINT or SIGTERM sets interrupt_signal() instead of ending the process
// (a second one ends it); the scheduler then finishes the step, writes a checkpoint and returns
// (RunControl::stop).
void catch_interrupts();

// Writes `w` as <out>/checkpoint_<step>.h5 (crash-safely, CheckpointWriter::write) and removes
// the older of those this process wrote, so that the last two remain. Returns the path.
std::string write_checkpoint(const CheckpointWriter& w, const std::string& out);

// A run stopped by a signal, after its checkpoint and summary.json were written; case_main
// exits with 128 + the signal.
struct Interrupted : std::runtime_error {
  Interrupted(const std::string& what, int sig) : std::runtime_error(what), signal(sig) {}
  int signal;
};

}  // namespace cdem
