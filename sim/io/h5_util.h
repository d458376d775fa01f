// Generic HDF5 helpers for run.h5 (HDF5 C API): an owning id, a file whose datasets are
// addressed by full path with the first axis as the row axis, and the two ways a file is
// changed safely. Every failure becomes H5Error("<path>: <what failed>").
//  - In place (update): files are created in the HDF5 1.10 format and changed as a SWMR
//    writer. SWMR orders every metadata write so that the file on disk is readable at any
//    instant; a process killed mid-write leaves a valid file whose datasets may be longer than
//    the checkpoint says, and the next writer cuts them back. The cost is that of the rows
//    written, whatever the file's length.
//  - By copy (rewrite): copy, change the copy, fsync, rename. For files of the older format
//    (run.h5 written before in-place appends) and for one-off derivations.
// Every chunk carries a Fletcher-32 checksum and the 1.10 format checksums its metadata, so a
// flipped byte anywhere is an error on reading, never a silently different value.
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
  // kAppend: in place as a SWMR writer; kWrite: a plain writer (of a private copy). Both clear
  // the "open for writing" flag a killed writer leaves: wetsim's folder lock already ensures
  // that no other writer is alive.
  enum class Mode { kCreate, kRead, kWrite, kAppend };
  File(std::string path, const std::string& actual, Mode mode);

  template <class T>
  T check(T v, std::string_view what) const {  // hid_t or herr_t: negative means failure
    if (v < 0) fail_h5(what);
    return v;
  }
  [[noreturn]] void error(std::string_view what) const { fail(path_, what); }
  void close() { check(file_.close(), "cannot close file"); }
  hid_t id() const { return file_; }

  void group(const std::string& name);
  void attr(const std::string& obj, const char* name, const std::vector<std::int32_t>& v);
  void attr(const std::string& obj, const char* name, const std::vector<std::string>& v,
            bool scalar = false);
  void attr(const std::string& obj, const char* name, const std::string& v) {
    attr(obj, name, std::vector<std::string>{v}, true);
  }
  template <class T>  // a scalar number (double, int32, int64)
  void scalar_attr(const std::string& obj, const char* name, T v) {
    scalar_attr_raw(obj, name, file_type<T>(), mem_type<T>(), &v);
  }
  // The `unit` and `description` string attributes that make an object self-describing.
  void describe(const std::string& obj, const std::string& unit, const std::string& description) {
    attr(obj, "unit", unit);
    attr(obj, "description", description);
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
  void scalar_attr_raw(const std::string& obj, const char* name, hid_t ftype, hid_t mtype,
                       const void* v);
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

// fsync of one file or folder (fails naming `path`).
void sync(const std::string& path, const std::string& target, bool dir);

// Throws H5Error("<path>: cannot write: <reason>") unless `path` can be opened for writing.
void check_writable(const std::string& path);

// Whether `path` is in the format that in-place updates need (superblock version 3 or later).
bool updatable_in_place(const std::string& path);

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

// Lets fn(File&) change `path` in place and makes the change durable; files of the older
// format go through rewrite.
template <class Fn>
void update(const std::string& path, Fn&& fn) {
  check_writable(path);  // HDF5 fails late and badly on a read-only file system
  if (!updatable_in_place(path)) return rewrite(path, fn);
  File f(path, path, File::Mode::kAppend);
  fn(f);
  f.close();
  sync(path, path, false);
}

}  // namespace wetsim::h5
