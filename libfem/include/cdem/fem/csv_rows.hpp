#pragma once
// A CSV table written as a run goes (docs/output.md): the header when opened, then each row as it
// comes, flushed to the operating system at once, so that a run killed at any moment (SIGKILL
// included) keeps every row it computed; at most the row being written is cut short.
#include <fstream>
#include <string>
#include <vector>

namespace cdem {

class CsvRows {
 public:
  CsvRows() = default;
  // Creates (truncates) `path` and writes the header; std::runtime_error naming the file if it
  // cannot be written.
  CsvRows(const std::string& path, const std::vector<std::string>& columns);
  bool is_open() const { return out_.is_open(); }
  // Writes one row (as many values as columns) and flushes it.
  void add(const std::vector<double>& row);

 private:
  std::string path_;
  std::size_t columns_ = 0;
  std::ofstream out_;
};

}  // namespace cdem
