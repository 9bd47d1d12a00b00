#include "hdf5_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace sph::hdf5 {
namespace {

[[noreturn]] void fail(const std::string& what) {
  // HDF5 does not say why a file operation failed; the OS errors a user can act on do.
  const int err = errno;
  const bool io = err == ENOSPC || err == EDQUOT || err == EIO || err == EROFS || err == EACCES ||
                  err == EMFILE;
  throw std::runtime_error("HDF5: cannot " + what +
                           (io ? std::string(": ") + std::strerror(err) : ""));
}

// Errors are reported through exceptions, not printed by the library.
void quiet() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
hid_t native_type<std::uint32_t>() {
  return H5T_NATIVE_UINT32;
}

void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0)
    throw std::runtime_error("cannot fsync " + path.string() + ": " + std::strerror(errno));
}

}  // namespace

Handle::Handle(hid_t id, Closer closer, const std::string& what) : id_(id), close_(closer) {
  if (id < 0) fail(what);
}

void Handle::reset() noexcept {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = H5I_INVALID_HID;
}

void Handle::close() {
  if (id_ >= 0 && close_ != nullptr) {
    const herr_t rc = close_(id_);
    id_ = H5I_INVALID_HID;
    if (rc < 0) fail("close an object");
  }
}

Handle create_file(const std::filesystem::path& path) {
  quiet();
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "create " + path.string());
}

Handle open_file(const std::filesystem::path& path) {
  quiet();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                "open " + path.string());
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group " + name);
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, "open group " + name);
}

bool has_link(hid_t parent, const std::string& name) {
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> list_links(hid_t group) {
  std::vector<std::string> names;
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
  return names;
}

template <class T>
void write_dataset(hid_t parent, const std::string& name, std::span<const T> values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create a dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT,
                        H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (n > 0 &&
      H5Dwrite(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail("write dataset " + name);
  }
}

template <class T>
void write_rows(hid_t parent, const std::string& name, std::span<const T> values,
                std::size_t columns) {
  const std::array<hsize_t, 2> dims{values.size() / columns, columns};
  Handle space(H5Screate_simple(2, dims.data(), nullptr), H5Sclose,
               "create a dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT,
                        H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (!values.empty() &&
      H5Dwrite(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail("write dataset " + name);
  }
}

template <class T>
std::vector<T> read_dataset(hid_t parent, const std::string& name) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
  Handle space(H5Dget_space(set.get()), H5Sclose, "read the dataspace of " + name);
  if (H5Sget_simple_extent_ndims(space.get()) != 1) fail("read " + name + ": not one-dimensional");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  std::vector<T> out(n);
  if (n > 0 &&
      H5Dread(set.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    fail("read dataset " + name);
  }
  return out;
}

template void write_dataset<double>(hid_t, const std::string&, std::span<const double>);
template void write_dataset<std::int64_t>(hid_t, const std::string&, std::span<const std::int64_t>);
template void write_dataset<std::uint8_t>(hid_t, const std::string&, std::span<const std::uint8_t>);
template void write_dataset<std::uint32_t>(hid_t, const std::string&,
                                           std::span<const std::uint32_t>);
template void write_rows<double>(hid_t, const std::string&, std::span<const double>, std::size_t);
template void write_rows<std::int64_t>(hid_t, const std::string&, std::span<const std::int64_t>,
                                       std::size_t);
template std::vector<double> read_dataset<double>(hid_t, const std::string&);
template std::vector<std::int64_t> read_dataset<std::int64_t>(hid_t, const std::string&);
template std::vector<std::uint8_t> read_dataset<std::uint8_t>(hid_t, const std::string&);
template std::vector<std::uint32_t> read_dataset<std::uint32_t>(hid_t, const std::string&);

namespace {
template <class T>
void write_scalar_attribute(hid_t obj, const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace for " + name);
  Handle attr(
      H5Acreate2(obj, name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose, "create attribute " + name);
  if (H5Awrite(attr.get(), native_type<T>(), &value) < 0) fail("write attribute " + name);
}
template <class T>
T read_scalar_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  T value{};
  if (H5Aread(attr.get(), native_type<T>(), &value) < 0) fail("read attribute " + name);
  return value;
}
}  // namespace

void write_attribute(hid_t obj, const std::string& name, double value) {
  write_scalar_attribute(obj, name, value);
}
void write_attribute(hid_t obj, const std::string& name, std::int64_t value) {
  write_scalar_attribute(obj, name, value);
}
double read_double_attribute(hid_t obj, const std::string& name) {
  return read_scalar_attribute<double>(obj, name);
}
std::int64_t read_int_attribute(hid_t obj, const std::string& name) {
  return read_scalar_attribute<std::int64_t>(obj, name);
}

void write_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace for " + name);
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "create attribute " + name);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(attr.get(), type.get(), padded.data()) < 0) fail("write attribute " + name);
}

std::string read_string_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "read the type of " + name);
  const std::size_t n = H5Tget_size(type.get());
  std::string value(n, '\0');
  if (H5Aread(attr.get(), type.get(), value.data()) < 0) fail("read attribute " + name);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  fsync_path(tmp, O_RDONLY);
  std::filesystem::rename(tmp, path);
  fsync_path(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path(),
             O_RDONLY | O_DIRECTORY);
}

}  // namespace sph::hdf5
