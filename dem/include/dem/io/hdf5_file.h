#pragma once
// Thin RAII wrapper over the HDF5 C API for datasets (1-D or N x k arrays of double, int64,
// uint32, uint8) and scalar attributes. Layout conventions are in docs/hdf5-layout.md.
// A writer creates "<file>.tmp.<pid>" and renames it onto <file> in commit(), so readers never
// see a half-written snapshot.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dem::io {

class Hdf5Writer {
 public:
  explicit Hdf5Writer(std::filesystem::path path);
  ~Hdf5Writer();  // closes and discards if commit() was not called
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// `columns` > 1 writes a (size/columns) x columns 2-D dataset. Missing groups are created.
  void write(const std::string& name, const std::vector<double>& data, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int64_t>& data,
             std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::uint32_t>& data,
             std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::uint8_t>& data,
             std::size_t columns = 1);
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, std::int64_t value);
  void attribute(const std::string& name, const std::string& value);
  /// Closes the file and moves it into place.
  void commit();

 private:
  template <class T>
  void write_typed(const std::string& name, const std::vector<T>& data, std::size_t columns,
                   long type);
  std::filesystem::path path_, tmp_;
  long file_ = -1;
  bool committed_ = false;
};

class Hdf5Reader {
 public:
  explicit Hdf5Reader(const std::filesystem::path& path);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool has(const std::string& name) const;
  std::vector<double> read_double(const std::string& name) const;
  std::vector<std::int64_t> read_int64(const std::string& name) const;
  std::vector<std::uint32_t> read_uint32(const std::string& name) const;
  std::vector<std::uint8_t> read_uint8(const std::string& name) const;
  double attribute_double(const std::string& name) const;
  std::int64_t attribute_int64(const std::string& name) const;
  std::string attribute_string(const std::string& name) const;

 private:
  template <class T>
  std::vector<T> read_typed(const std::string& name, long type) const;
  std::filesystem::path path_;
  long file_ = -1;
};

}  // namespace dem::io
