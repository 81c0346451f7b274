#include "dem/io/vtk_writer.h"

#include <cstdint>
#include <sstream>

#include "dem/core/error.h"
#include "dem/io/atomic_file.h"

namespace dem::io {

namespace {
constexpr std::uint8_t vtk_vertex = 1;
constexpr std::uint8_t vtk_line = 3;

// Appended-data block: UInt64 byte count followed by the raw bytes.
template <class T>
void append_block(std::string& blob, const std::vector<T>& data) {
  const std::uint64_t bytes = data.size() * sizeof(T);
  blob.append(reinterpret_cast<const char*>(&bytes), sizeof(bytes));
  blob.append(reinterpret_cast<const char*>(data.data()), bytes);
}
}  // namespace

VtuWriter::VtuWriter(std::vector<Vec3> points) : points_(std::move(points)) {}

VtuWriter::VtuWriter(std::vector<Vec3> points, std::vector<std::pair<index_t, index_t>> lines)
    : points_(std::move(points)), lines_(std::move(lines)) {
  for (const auto& [a, b] : lines_)
    if (a >= points_.size() || b >= points_.size())
      throw std::logic_error("VtuWriter: line references a missing point");
}

std::size_t VtuWriter::n_cells() const { return lines_.empty() ? points_.size() : lines_.size(); }

void VtuWriter::add_point_scalar(const std::string& name, std::vector<double> values) {
  if (values.size() != points_.size()) throw std::logic_error("point scalar size mismatch: " + name);
  point_data_.push_back({name, 1, false, std::move(values), {}});
}
void VtuWriter::add_point_integer(const std::string& name, std::vector<int> values) {
  if (values.size() != points_.size()) throw std::logic_error("point int size mismatch: " + name);
  point_data_.push_back({name, 1, true, {}, std::move(values)});
}
void VtuWriter::add_point_vector(const std::string& name, std::vector<Vec3> values) {
  if (values.size() != points_.size()) throw std::logic_error("point vector size mismatch: " + name);
  std::vector<double> flat;
  flat.reserve(3 * values.size());
  for (const auto& v : values) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  point_data_.push_back({name, 3, false, std::move(flat), {}});
}
void VtuWriter::add_cell_scalar(const std::string& name, std::vector<double> values) {
  if (values.size() != n_cells()) throw std::logic_error("cell scalar size mismatch: " + name);
  cell_data_.push_back({name, 1, false, std::move(values), {}});
}
void VtuWriter::add_cell_vector(const std::string& name, std::vector<Vec3> values) {
  if (values.size() != n_cells()) throw std::logic_error("cell vector size mismatch: " + name);
  std::vector<double> flat;
  for (const auto& v : values) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  cell_data_.push_back({name, 3, false, std::move(flat), {}});
}

void VtuWriter::write(const std::filesystem::path& path) const {
  std::ostringstream xml;
  std::string blob;
  auto data_array = [&](const std::string& type, const std::string& name, int components,
                        auto&& append) {
    xml << "        <DataArray type=\"" << type << "\" Name=\"" << name
        << "\" NumberOfComponents=\"" << components << "\" format=\"appended\" offset=\""
        << blob.size() << "\"/>\n";
    append();
  };

  const std::size_t cells = n_cells();
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << points_.size() << "\" NumberOfCells=\"" << cells
      << "\">\n";

  auto write_arrays = [&](const std::vector<Array>& arrays) {
    for (const auto& a : arrays) {
      if (a.integer)
        data_array("Int32", a.name, a.components, [&] { append_block(blob, a.int_data); });
      else
        data_array("Float64", a.name, a.components, [&] { append_block(blob, a.real_data); });
    }
  };
  xml << "      <PointData>\n";
  write_arrays(point_data_);
  xml << "      </PointData>\n      <CellData>\n";
  write_arrays(cell_data_);
  xml << "      </CellData>\n      <Points>\n";
  {
    std::vector<double> flat;
    flat.reserve(3 * points_.size());
    for (const auto& p : points_) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
    data_array("Float64", "Points", 3, [&] { append_block(blob, flat); });
  }
  xml << "      </Points>\n      <Cells>\n";
  {
    std::vector<std::int64_t> connectivity, offsets;
    std::vector<std::uint8_t> types;
    if (lines_.empty()) {
      for (std::size_t i = 0; i < points_.size(); ++i) {
        connectivity.push_back(std::int64_t(i));
        offsets.push_back(std::int64_t(i + 1));
        types.push_back(vtk_vertex);
      }
    } else {
      for (std::size_t i = 0; i < lines_.size(); ++i) {
        connectivity.push_back(lines_[i].first);
        connectivity.push_back(lines_[i].second);
        offsets.push_back(std::int64_t(2 * (i + 1)));
        types.push_back(vtk_line);
      }
    }
    data_array("Int64", "connectivity", 1, [&] { append_block(blob, connectivity); });
    data_array("Int64", "offsets", 1, [&] { append_block(blob, offsets); });
    data_array("UInt8", "types", 1, [&] { append_block(blob, types); });
  }
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";
  const std::string head = xml.str();
  write_atomically(
      path,
      [&](std::ostream& out) {
        out << head;
        out.write(blob.data(), std::streamsize(blob.size()));
        out << "\n  </AppendedData>\n</VTKFile>\n";
      },
      true);
}

void PvdSeries::add(double time, const std::filesystem::path& file) {
  entries_.emplace_back(time, file.lexically_relative(path_.parent_path()).string());
  write_atomically(path_, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
        << "  <Collection>\n";
    out.precision(12);
    for (const auto& [t, f] : entries_)
      out << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace dem::io
