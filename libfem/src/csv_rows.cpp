#include "cdem/fem/csv_rows.hpp"

#include <sstream>
#include <stdexcept>

namespace cdem {

CsvRows::CsvRows(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()), out_(path, std::ios::trunc) {
  for (std::size_t c = 0; c < columns.size(); ++c) out_ << (c ? "," : "") << columns[c];
  out_ << "\n" << std::flush;
  if (!out_) throw std::runtime_error(path + ": cannot write the file");
}

void CsvRows::add(const std::vector<double>& row) {
  if (row.size() != columns_)
    throw std::logic_error(path_ + ": a row of " + std::to_string(row.size()) + " values for " +
                           std::to_string(columns_) + " columns");
  // The whole line is formatted first and written at once, so the stream's buffer never holds half
  // a row when it is flushed.
  std::ostringstream line;
  line.precision(10);
  for (std::size_t c = 0; c < row.size(); ++c) line << (c ? "," : "") << row[c];
  line << "\n";
  out_ << line.str() << std::flush;
  if (!out_) throw std::runtime_error(path_ + ": cannot write the file");
}

}  // namespace cdem
