#include "restart.hpp"

#include <csignal>
#include <deque>
#include <filesystem>

namespace cdem {

std::atomic<int>& interrupt_signal() {
  static std::atomic<int> sig{0};
  static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");
  return sig;
}

namespace {
extern "C" void on_interrupt(int sig) { interrupt_signal().store(sig); }
}  // namespace

void catch_interrupts() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sa.sa_flags = SA_RESETHAND;  // once: a second Ctrl-C ends the process at once
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string write_checkpoint(const CheckpointWriter& w, const std::string& out) {
  static std::deque<std::string> written;  // by this process, oldest first
  const std::string path = out + "/checkpoint_" + std::to_string(w.step()) + ".h5";
  w.write(path);
  std::erase(written, path);
  written.push_back(path);
  while (written.size() > 2) {
    std::error_code ec;
    std::filesystem::remove(written.front(), ec);
    written.pop_front();
  }
  return path;
}

}  // namespace cdem
