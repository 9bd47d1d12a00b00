// RAII handles and typed helpers over the HDF5 C API (private to the solver library). Every
// failure throws std::runtime_error naming the file and object.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace sph::hdf5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer, const std::string& what);
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  // Closes now, reporting a failure (a file's close is where its data reaches the disk).
  void close();

 private:
  void reset() noexcept;
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

Handle create_file(const std::filesystem::path& path);
Handle open_file(const std::filesystem::path& path);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool has_link(hid_t parent, const std::string& name);
std::vector<std::string> list_links(hid_t group);

template <class T>
void write_dataset(hid_t parent, const std::string& name, std::span<const T> values);
template <class T>
std::vector<T> read_dataset(hid_t parent, const std::string& name);
// A 2-D dataset of values.size() / columns rows, `values` row after row.
template <class T>
void write_rows(hid_t parent, const std::string& name, std::span<const T> values,
                std::size_t columns);

void write_attribute(hid_t obj, const std::string& name, double value);
void write_attribute(hid_t obj, const std::string& name, std::int64_t value);
void write_attribute(hid_t obj, const std::string& name, const std::string& value);
double read_double_attribute(hid_t obj, const std::string& name);
std::int64_t read_int_attribute(hid_t obj, const std::string& name);
std::string read_string_attribute(hid_t obj, const std::string& name);

// Writes a file crash-safely: `write` fills `path`.tmp, which is closed, fsynced and renamed
// over `path`; the folder is fsynced too. A reader never sees a half-written file.
template <class F>
void write_atomically(const std::filesystem::path& path, F&& write);
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& path);

template <class F>
void write_atomically(const std::filesystem::path& path, F&& write) {
  auto tmp = path;
  tmp += ".tmp";
  {
    Handle file = create_file(tmp);
    write(file.get());
    file.close();
  }
  commit_file(tmp, path);
}

}  // namespace sph::hdf5
