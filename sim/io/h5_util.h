// Generic HDF5 helpers for run.h5 (HDF5 C API): an owning id, a file whose datasets are
// addressed by full path with the first axis as the row axis, and the copy-modify-rename cycle
// that makes every change atomic. Every failure becomes H5Error("<path>: <what failed>").
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/h5_error.h"

namespace wetsim::h5 {

[[noreturn]] void fail(const std::string& path, std::string_view what);
void quiet();  // turns off HDF5's own printing of its error stack

class Id {  // owns one hid_t
 public:
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id& operator=(Id&&) = delete;
  ~Id() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }
  herr_t close() { return id_ >= 0 ? close_(std::exchange(id_, -1)) : 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

template <class T>
hid_t mem_type() {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, std::int32_t> ||
                std::is_same_v<T, std::int64_t>);
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
}
template <class T>
hid_t file_type() {  // little endian on disk, whatever the machine
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_STD_I64LE;
}

// An open HDF5 file. `path` names it in messages (run.h5 even while run.h5.tmp is open).
class File {
 public:
  enum class Mode { kCreate, kRead, kWrite };
  File(std::string path, const std::string& actual, Mode mode);

  template <class T>
  T check(T v, std::string_view what) const {  // hid_t or herr_t: negative means failure
    if (v < 0) fail_h5(what);
    return v;
  }
  [[noreturn]] void error(std::string_view what) const { fail(path_, what); }
  void close() { check(file_.close(), "cannot close file"); }

  void group(const std::string& name);
  void attr(const std::string& obj, const char* name, const std::vector<std::int32_t>& v);
  void attr(const std::string& obj, const char* name, const std::vector<std::string>& v,
            bool scalar = false);
  void attr(const std::string& obj, const char* name, const std::string& v) {
    attr(obj, name, std::vector<std::string>{v}, true);
  }
  std::string read_attr(const std::string& obj, const char* name) const;
  void delete_attr(const std::string& obj, const char* name);

  // A fixed-size dataset of shape `dims` holding `v`.
  template <class T>
  void fixed(const std::string& name, const std::vector<T>& v, const std::vector<hsize_t>& dims) {
    fixed_raw(name, file_type<T>(), mem_type<T>(), dims, v.empty() ? nullptr : v.data());
  }
  // An empty dataset of shape [0, inner...], extendible along the first axis.
  template <class T>
  void extendible(const std::string& name, const std::vector<hsize_t>& inner, hsize_t chunk) {
    extendible_raw(name, file_type<T>(), inner, chunk);
  }

  std::vector<hsize_t> dims(const std::string& name) const;
  hsize_t rows(const std::string& name) const { return dims(name)[0]; }
  void resize(const std::string& name, hsize_t rows);  // sets the length of the first axis

  // Appends `rows` rows; `v` must hold exactly rows x (the dataset's row size) values.
  template <class T>
  void append(const std::string& name, const std::vector<T>& v, hsize_t rows) {
    append_raw(name, mem_type<T>(), v.data(), v.size(), rows);
  }
  template <class T>
  std::vector<T> read(const std::string& name, hsize_t start, hsize_t rows) const {
    std::vector<T> v(rows * row_size(checked_dims(name, start, rows)));
    if (!v.empty()) read_raw(name, mem_type<T>(), start, rows, v.data());
    return v;
  }
  template <class T>
  std::vector<T> read_all(const std::string& name) const {
    return read<T>(name, 0, rows(name));
  }

 private:
  [[noreturn]] void fail_h5(std::string_view what) const;
  hid_t open_file(const std::string& actual, Mode mode) const;
  Id space(const std::vector<hsize_t>& dims) const;
  Id vlen_string() const;
  Id dopen(const std::string& name) const;
  std::vector<hsize_t> checked_dims(const std::string& name, hsize_t start, hsize_t rows) const;
  static hsize_t row_size(const std::vector<hsize_t>& dims);
  void fixed_raw(const std::string& name, hid_t ftype, hid_t mtype,
                 const std::vector<hsize_t>& dims, const void* data);
  void extendible_raw(const std::string& name, hid_t ftype, const std::vector<hsize_t>& inner,
                      hsize_t chunk);
  void append_raw(const std::string& name, hid_t mtype, const void* data, std::size_t values,
                  hsize_t rows);
  struct Selection {  // rows start..start+rows of a dataset, and a memory space to match
    Id dataset, file, memory;
  };
  Selection select(const std::string& name, hsize_t start, hsize_t rows) const;
  void read_raw(const std::string& name, hid_t mtype, hsize_t start, hsize_t rows, void* buf) const;

  std::string path_;
  Id lcpl_;  // creates missing intermediate groups
  Id file_;  // declared last: closed first
};

// Makes the finished file `tmp` durable and renames it over `path` (then syncs the folder).
void commit(const std::string& path, const std::string& tmp);

struct TmpGuard {  // removes a temporary file unless it was committed
  explicit TmpGuard(std::string path) : tmp(std::move(path)) {}
  TmpGuard(const TmpGuard&) = delete;
  TmpGuard& operator=(const TmpGuard&) = delete;
  ~TmpGuard();
  std::string tmp;
  bool keep = false;
};

void copy_file(const std::string& path, const std::string& tmp);

// Copies path to path.tmp, lets fn(File&) change the copy, and renames it over path.
template <class Fn>
void rewrite(const std::string& path, Fn&& fn) {
  TmpGuard guard{path + ".tmp"};
  copy_file(path, guard.tmp);
  File f(path, guard.tmp, File::Mode::kWrite);
  fn(f);
  f.close();
  commit(path, guard.tmp);
  guard.keep = true;
}

}  // namespace wetsim::h5
