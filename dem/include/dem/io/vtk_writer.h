#pragma once
// VTK XML unstructured grids (.vtu) of points (VTK_VERTEX) or line segments (VTK_LINE) with
// point/cell data, binary-appended, plus .pvd time series for ParaView. Written by hand because
// the format is small and this keeps dem/ free of the VTK libraries; tests read the files back
// with VTK's own vtkXMLUnstructuredGridReader.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dem/core/types.h"

namespace dem::io {

class VtuWriter {
 public:
  /// Points, each its own vertex cell.
  explicit VtuWriter(std::vector<Vec3> points);
  /// Points plus line cells (pairs of point indices), e.g. contacts between particle centres.
  VtuWriter(std::vector<Vec3> points, std::vector<std::pair<index_t, index_t>> lines);

  void add_point_scalar(const std::string& name, std::vector<double> values);
  void add_point_integer(const std::string& name, std::vector<int> values);
  void add_point_vector(const std::string& name, std::vector<Vec3> values);
  void add_cell_scalar(const std::string& name, std::vector<double> values);
  void add_cell_vector(const std::string& name, std::vector<Vec3> values);

  /// Writes atomically.
  void write(const std::filesystem::path& path) const;

 private:
  struct Array {
    std::string name;
    int components;
    bool integer;
    std::vector<double> real_data;
    std::vector<int> int_data;
  };
  std::size_t n_cells() const;
  std::vector<Vec3> points_;
  std::vector<std::pair<index_t, index_t>> lines_;
  std::vector<Array> point_data_, cell_data_;
};

/// A ParaView collection: one (time, file) entry per written snapshot; rewritten atomically
/// after every addition so it is always valid.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  void add(double time, const std::filesystem::path& file);

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace dem::io
