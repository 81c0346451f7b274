#include "dem/io/csv_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "dem/core/error.h"

namespace dem::io {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(trim(cell));
  return cells;
}

}  // namespace

CsvFile::CsvFile(const std::filesystem::path& path) : path_(path) {
  std::ifstream in(path);
  if (!in) throw InputError(cat(path.string(), ": cannot open the file"));
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto cells = split(t);
    if (header_.empty()) {
      header_ = std::move(cells);
      continue;
    }
    if (cells.size() != header_.size())
      throw InputError(cat(path.string(), ":", number, ": ", cells.size(), " cells, expected ",
                           header_.size(), " as in the header"));
    rows_.push_back({number, std::move(cells)});
  }
  if (header_.empty()) throw InputError(cat(path.string(), ": no header row"));
}

std::optional<std::size_t> CsvFile::find_column(const std::string& name) const {
  for (std::size_t k = 0; k < header_.size(); ++k)
    if (header_[k] == name) return k;
  return std::nullopt;
}

std::size_t CsvFile::column(const std::string& name) const {
  if (auto k = find_column(name)) return *k;
  std::string known;
  for (const auto& h : header_) known += (known.empty() ? "" : ",") + h;
  throw InputError(cat(path_.string(), ": no column '", name, "' (header: ", known, ")"));
}

std::string CsvFile::where(std::size_t row) const {
  return cat(path_.string(), ":", rows_[row].line, ": ");
}

std::string CsvFile::where(std::size_t row, std::size_t col) const {
  return cat(path_.string(), ":", rows_[row].line, ": column ", col + 1, " (", header_[col],
             "): ");
}

double CsvFile::number(std::size_t row, std::size_t col) const {
  const std::string& s = text(row, col);
  if (s.empty()) throw InputError(where(row, col) + "empty, expected a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(where(row, col) + "'" + s + "' is not a finite number");
  return v;
}

double CsvFile::number_or(std::size_t row, std::size_t col, double fallback) const {
  return text(row, col).empty() ? fallback : number(row, col);
}

}  // namespace dem::io
