#pragma once
// Tabular results as CSV: a header row with units in the column names ("time_s"), then rows.
#include <filesystem>
#include <string>
#include <vector>

namespace dem::io {

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);
  /// Appends one row; its length must match the number of columns.
  void add_row(const std::vector<double>& values);
  /// Appends a row whose leading cells are text (e.g. a recipe name).
  void add_row(const std::vector<std::string>& text, const std::vector<double>& values);
  std::size_t n_rows() const { return rows_.size(); }
  /// Writes the table atomically; `comments` become leading "# " lines.
  void write(const std::filesystem::path& path, const std::vector<std::string>& comments = {}) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace dem::io
