#include "input_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <unistd.h>

namespace cdem::fuzz {

std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& tag,
                        const std::string& extension) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/cdem-fuzz-" + std::to_string(getpid()) + "-" +
                           tag + extension;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  // The harness's own failure, not the input's: std::runtime_error breaks the contract on purpose.
  if (!f) throw std::runtime_error(path + ": cannot write the fuzz input");
  const bool ok = std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": cannot write the fuzz input");
  return path;
}

}  // namespace cdem::fuzz
