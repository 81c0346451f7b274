#pragma once
// Reading the reference CSV tables: leading and interspersed "#" comment lines, one header row,
// then rows of comma-separated cells. Every cell remembers its file line and column, so a bad
// value is reported as "<file>:<line>: column <k> (<header>): <what was expected>"
// (dem::InputError, exit code 2).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dem::io {

class CsvFile {
 public:
  /// Reads and splits the whole file. Throws InputError if it cannot be opened, has no header,
  /// or a row has a different number of cells than the header.
  explicit CsvFile(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t n_rows() const { return rows_.size(); }

  /// Index of column `name`; throws InputError (naming the file and the header) if absent.
  std::size_t column(const std::string& name) const;
  std::optional<std::size_t> find_column(const std::string& name) const;

  /// Raw text of a cell (surrounding blanks removed).
  const std::string& text(std::size_t row, std::size_t col) const { return rows_[row].cells[col]; }
  /// A finite number; throws InputError with file, line and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  /// A finite number, or `fallback` if the cell is empty.
  double number_or(std::size_t row, std::size_t col, double fallback) const;
  /// Line number (1-based) of a row in the file.
  std::size_t line(std::size_t row) const { return rows_[row].line; }

  /// "<file>:<line>: column <k> (<header>): " + what, as an InputError message.
  std::string where(std::size_t row, std::size_t col) const;
  std::string where(std::size_t row) const;

 private:
  struct Row {
    std::size_t line = 0;
    std::vector<std::string> cells;
  };
  std::filesystem::path path_;
  std::vector<std::string> header_;
  std::vector<Row> rows_;
};

}  // namespace dem::io
