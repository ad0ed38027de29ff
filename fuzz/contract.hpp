#pragma once
// The harness contract (docs/testing.md "Fuzzing"): an input either succeeds or is refused with the
// project's InputError carrying a message. Any other exception is a finding: it is printed with its
// type and the process aborts, which libFuzzer reports as a crash and a corpus replay as a failure.
// Crashes, hangs, leaks and sanitizer reports are findings by themselves.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

#include "cdem/fem/errors.hpp"

namespace cdem::fuzz {

template <class F>
int run_contract(F&& body) {
  try {
    body();
  } catch (const InputError& e) {
    // CDEM_FUZZ_VERBOSE=1 prints the refusals, to see which seeds are refused and why.
    if (std::getenv("CDEM_FUZZ_VERBOSE")) std::fprintf(stderr, "InputError: %s\n", e.what());
    // A refusal must say why: an empty message names no key, file, element or particle.
    if (e.what()[0] == '\0') {
      std::fprintf(stderr, "fuzz contract: an InputError with an empty message\n");
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz contract: %s escaped (not an InputError): %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz contract: an exception that is no std::exception escaped\n");
    std::abort();
  }
  return 0;
}

}  // namespace cdem::fuzz
