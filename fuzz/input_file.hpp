#pragma once
// The mesh and particle readers take a path, so a harness writes its input to a file of its own
// (one per process, so that parallel campaigns and replays do not share it) and reads it back.
#include <cstddef>
#include <cstdint>
#include <string>

namespace cdem::fuzz {

// Writes `size` bytes to $TMPDIR (or /tmp)/cdem-fuzz-<pid>-<tag><extension>, replacing what the
// previous input left, and returns the path.
std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& tag,
                        const std::string& extension);

}  // namespace cdem::fuzz
