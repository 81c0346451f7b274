#include "dem/io/vtk_reader.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "dem/core/error.h"

namespace dem::io {

namespace {

// The value of attribute `key` in the XML tag that starts at `tag` (empty if absent).
std::string attribute(const std::string& text, std::size_t tag, const std::string& key) {
  const std::size_t end = text.find('>', tag);
  const std::size_t at = text.find(" " + key + "=\"", tag);
  if (at == std::string::npos || at > end) return {};
  const std::size_t from = at + key.size() + 3;
  return text.substr(from, text.find('"', from) - from);
}

}  // namespace

VtuPoints read_vtu_points(const std::filesystem::path& path, const std::string& array_name, int components) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(cat("cannot open '", path.string(), "'"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& what) {
    return InputError(cat(path.string(), ": ", what, " (expected a .vtu written by anode)"));
  };
  if (text.find("header_type=\"UInt64\"") == std::string::npos || text.find("byte_order=\"LittleEndian\"") == std::string::npos)
    throw bad("not a little-endian UInt64-header VTK file");
  const std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
  if (appended == std::string::npos) throw bad("no raw appended data");
  const std::size_t data = text.find('_', appended);
  if (data == std::string::npos) throw bad("no raw appended data");
  const std::size_t piece = text.find("<Piece ");
  if (piece == std::string::npos) throw bad("no Piece");
  const std::size_t n = std::size_t(std::stoull(attribute(text, piece, "NumberOfPoints")));
  // A Float64 array of `count` values at the appended offset of the DataArray tag at `tag`.
  const auto block = [&](std::size_t tag, std::size_t count) {
    if (attribute(text, tag, "type") != "Float64" || attribute(text, tag, "format") != "appended")
      throw bad("array '" + attribute(text, tag, "Name") + "' is not appended Float64");
    const std::size_t at = data + 1 + std::size_t(std::stoull(attribute(text, tag, "offset")));
    std::uint64_t bytes = 0;
    if (at + sizeof bytes > text.size()) throw bad("truncated appended data");
    std::memcpy(&bytes, text.data() + at, sizeof bytes);
    if (bytes != count * sizeof(double) || at + sizeof bytes + bytes > text.size())
      throw bad("array '" + attribute(text, tag, "Name") + "' has the wrong size");
    std::vector<double> v(count);
    std::memcpy(v.data(), text.data() + at + sizeof bytes, bytes);
    return v;
  };
  const auto find_array = [&](const std::string& name) {
    for (std::size_t tag = text.find("<DataArray "); tag != std::string::npos && tag < appended;
         tag = text.find("<DataArray ", tag + 1))
      if (attribute(text, tag, "Name") == name) return tag;
    throw bad("no array '" + name + "'");
  };
  VtuPoints out;
  const std::vector<double> flat = block(find_array("Points"), 3 * n);
  out.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.points.emplace_back(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  if (!array_name.empty()) out.array = block(find_array(array_name), std::size_t(components) * n);
  return out;
}

}  // namespace dem::io
