#include "dem/io/hdf5_file.h"

#include <hdf5.h>

#include "dem/core/error.h"
#include "dem/io/atomic_file.h"

namespace dem::io {

namespace {
hid_t as_hid(long id) { return static_cast<hid_t>(id); }

struct QuietHdf5Errors {  // HDF5 prints its own stack traces unless told not to
  QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const QuietHdf5Errors quiet_errors;
}  // namespace

Hdf5Writer::Hdf5Writer(std::filesystem::path path)
    : path_(std::move(path)), tmp_(temporary_name(path_)) {
  const hid_t f = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw InputError(cat("cannot create HDF5 file ", tmp_));
  file_ = long(f);
}

Hdf5Writer::~Hdf5Writer() {
  if (!committed_ && file_ >= 0) {
    H5Fclose(as_hid(file_));
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

template <class T>
void Hdf5Writer::write_typed(const std::string& name, const std::vector<T>& data,
                             std::size_t columns, long type) {
  if (columns == 0 || data.size() % columns != 0)
    throw std::logic_error("HDF5 dataset " + name + ": size is not a multiple of columns");
  const hsize_t dims[2] = {hsize_t(data.size() / columns), hsize_t(columns)};
  const hid_t space = H5Screate_simple(columns > 1 ? 2 : 1, dims, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t set = H5Dcreate2(as_hid(file_), name.c_str(), as_hid(type), space, lcpl,
                               H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (set < 0) {
    H5Sclose(space);
    throw InputError(cat("cannot create dataset ", name, " in ", tmp_));
  }
  const herr_t rc = data.empty() ? 0
                                 : H5Dwrite(set, as_hid(type), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                            data.data());
  H5Dclose(set);
  H5Sclose(space);
  if (rc < 0) throw InputError(cat("cannot write dataset ", name, " in ", tmp_));
}

void Hdf5Writer::write(const std::string& n, const std::vector<double>& d, std::size_t c) {
  write_typed(n, d, c, long(H5T_NATIVE_DOUBLE));
}
void Hdf5Writer::write(const std::string& n, const std::vector<std::int64_t>& d, std::size_t c) {
  write_typed(n, d, c, long(H5T_NATIVE_INT64));
}
void Hdf5Writer::write(const std::string& n, const std::vector<std::uint32_t>& d,
                       std::size_t c) {
  write_typed(n, d, c, long(H5T_NATIVE_UINT32));
}
void Hdf5Writer::write(const std::string& n, const std::vector<std::uint8_t>& d, std::size_t c) {
  write_typed(n, d, c, long(H5T_NATIVE_UINT8));
}

namespace {
void write_attribute(hid_t file, const std::string& name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) {
    H5Sclose(space);
    throw InputError("cannot create HDF5 attribute " + name);
  }
  H5Awrite(attr, type, value);
  H5Aclose(attr);
  H5Sclose(space);
}
}  // namespace

void Hdf5Writer::attribute(const std::string& name, double value) {
  write_attribute(as_hid(file_), name, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5Writer::attribute(const std::string& name, std::int64_t value) {
  write_attribute(as_hid(file_), name, H5T_NATIVE_INT64, &value);
}
void Hdf5Writer::attribute(const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  write_attribute(as_hid(file_), name, type, value.c_str());
  H5Tclose(type);
}

void Hdf5Writer::commit() {
  if (committed_) return;
  if (H5Fclose(as_hid(file_)) < 0) throw InputError(cat("cannot close HDF5 file ", tmp_));
  file_ = -1;
  commit_file(tmp_, path_);
  committed_ = true;
}

Hdf5Reader::Hdf5Reader(const std::filesystem::path& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw InputError(cat("HDF5 file ", path, " does not exist"));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(cat(path, " is not a readable HDF5 file"));
  file_ = long(f);
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(as_hid(file_));
}

bool Hdf5Reader::has(const std::string& name) const {
  // Check each path component so that a missing group is not an error.
  std::size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, pos);
    if (!prefix.empty() && H5Lexists(as_hid(file_), prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (pos == std::string::npos) return true;
  }
}

template <class T>
std::vector<T> Hdf5Reader::read_typed(const std::string& name, long type) const {
  if (!has(name)) throw InputError(cat(path_, ": dataset '", name, "' is missing"));
  const hid_t set = H5Dopen2(as_hid(file_), name.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> data(std::size_t(n > 0 ? n : 0));
  herr_t rc = 0;
  if (!data.empty()) rc = H5Dread(set, as_hid(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Sclose(space);
  H5Dclose(set);
  if (rc < 0) throw InputError(cat(path_, ": cannot read dataset '", name, "'"));
  return data;
}

std::vector<double> Hdf5Reader::read_double(const std::string& n) const {
  return read_typed<double>(n, long(H5T_NATIVE_DOUBLE));
}
std::vector<std::int64_t> Hdf5Reader::read_int64(const std::string& n) const {
  return read_typed<std::int64_t>(n, long(H5T_NATIVE_INT64));
}
std::vector<std::uint32_t> Hdf5Reader::read_uint32(const std::string& n) const {
  return read_typed<std::uint32_t>(n, long(H5T_NATIVE_UINT32));
}
std::vector<std::uint8_t> Hdf5Reader::read_uint8(const std::string& n) const {
  return read_typed<std::uint8_t>(n, long(H5T_NATIVE_UINT8));
}

namespace {
hid_t open_attribute(hid_t file, const std::filesystem::path& path, const std::string& name) {
  if (H5Aexists(file, name.c_str()) <= 0)
    throw InputError(cat(path, ": attribute '", name, "' is missing"));
  return H5Aopen(file, name.c_str(), H5P_DEFAULT);
}
}  // namespace

double Hdf5Reader::attribute_double(const std::string& name) const {
  const hid_t a = open_attribute(as_hid(file_), path_, name);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}
std::int64_t Hdf5Reader::attribute_int64(const std::string& name) const {
  const hid_t a = open_attribute(as_hid(file_), path_, name);
  std::int64_t v = 0;
  H5Aread(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  return v;
}
std::string Hdf5Reader::attribute_string(const std::string& name) const {
  const hid_t a = open_attribute(as_hid(file_), path_, name);
  const hid_t type = H5Aget_type(a);
  std::string v(H5Tget_size(type), '\0');
  H5Aread(a, type, v.data());
  H5Tclose(type);
  H5Aclose(a);
  v.resize(v.find('\0') == std::string::npos ? v.size() : v.find('\0'));
  return v;
}

}  // namespace dem::io
