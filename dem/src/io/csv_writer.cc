#include "dem/io/csv_writer.h"

#include <iomanip>
#include <sstream>

#include "dem/core/error.h"
#include "dem/io/atomic_file.h"

namespace dem::io {

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvTable::add_row(const std::vector<double>& values) { add_row({}, values); }

void CsvTable::add_row(const std::vector<std::string>& text, const std::vector<double>& values) {
  if (text.size() + values.size() != columns_.size())
    throw std::logic_error(cat("CSV row has ", text.size() + values.size(), " cells, table has ",
                               columns_.size(), " columns"));
  std::vector<std::string> row = text;
  for (const double v : values) {
    std::ostringstream s;
    s << std::setprecision(10) << v;
    row.push_back(s.str());
  }
  rows_.push_back(std::move(row));
}

void CsvTable::write(const std::filesystem::path& path,
                     const std::vector<std::string>& comments) const {
  write_atomically(path, [&](std::ostream& out) {
    for (const auto& c : comments) out << "# " << c << '\n';
    for (std::size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << columns_[i];
    out << '\n';
    for (const auto& row : rows_) {
      for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
      out << '\n';
    }
  });
}

}  // namespace dem::io
