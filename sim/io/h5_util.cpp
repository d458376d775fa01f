#include "io/h5_util.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace wetsim::h5 {

namespace fs = std::filesystem;

void fail(const std::string& path, std::string_view what) {
  throw H5Error(fmt::format("{}: {}", path, what));
}

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {

// The innermost message on HDF5's error stack (the actual cause); clears the stack.
std::string h5_reason() {
  std::string out;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* d) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(d) = e->desc;
        return 0;
      },
      &out);
  H5Eclear2(H5E_DEFAULT);
  return out;
}

}  // namespace

void sync(const std::string& path, const std::string& target, bool dir) {
  const int fd = ::open(target.c_str(), dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) fail(path, fmt::format("cannot open {}: {}", target, std::strerror(errno)));
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  if (rc != 0 && !(dir && err == EINVAL))  // some file systems cannot sync a directory
    fail(path, fmt::format("cannot fsync {}: {}", target, std::strerror(err)));
}

File::File(std::string path, const std::string& actual, Mode mode)
    : path_(std::move(path)),
      lcpl_(check(H5Pcreate(H5P_LINK_CREATE), "cannot create property list"), H5Pclose),
      file_(open_file(actual, mode), H5Fclose) {
  check(H5Pset_create_intermediate_group(lcpl_, 1), "cannot set property");
}

void File::fail_h5(std::string_view what) const {
  const std::string why = h5_reason();
  error(why.empty() ? std::string(what) : fmt::format("{} ({})", what, why));
}

hid_t File::open_file(const std::string& actual, Mode mode) const {
  // Semi close degree: closing fails rather than lingers if an object was left open.
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list"), H5Pclose);
  check(H5Pset_fclose_degree(fapl, H5F_CLOSE_SEMI), "cannot set property");
  if (mode == Mode::kCreate || mode == Mode::kAppend)  // SWMR needs the 1.10 format
    check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST), "cannot set property");
  if (mode == Mode::kCreate)
    return check(H5Fcreate(actual.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl),
                 "cannot create " + actual);
  std::error_code ec;
  if (!fs::is_regular_file(actual, ec)) error("no such file");
  if (mode == Mode::kRead) {
    const hid_t f = H5Fopen(actual.c_str(), H5F_ACC_RDONLY, fapl);
    if (f >= 0) return f;
    // A file whose writer was killed still says it is being written; read it as SWMR does.
    H5Eclear2(H5E_DEFAULT);
    return check(H5Fopen(actual.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl),
                 "cannot open as an HDF5 file");
  }
  hbool_t clear = 1;  // a library property of the file access list (what h5clear -s sets)
  check(H5Pset(fapl, "clear_status_flags", &clear), "cannot set property");
  return check(
      H5Fopen(actual.c_str(),
              mode == Mode::kAppend ? H5F_ACC_RDWR | H5F_ACC_SWMR_WRITE : H5F_ACC_RDWR, fapl),
      "cannot open as an HDF5 file");
}

namespace {
// Every chunk checksummed: a flipped byte fails the read that meets it.
Id chunked(const File& f, const std::vector<hsize_t>& chunk) {
  Id p(f.check(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list"), H5Pclose);
  f.check(H5Pset_chunk(p, int(chunk.size()), chunk.data()), "cannot set chunking");
  f.check(H5Pset_fletcher32(p), "cannot set the checksum filter");
  return p;
}
}  // namespace

void check_writable(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail(path, fmt::format("cannot write: {}", std::strerror(errno)));
  ::close(fd);
}

bool updatable_in_place(const std::string& path) {
  File f(path, path, File::Mode::kRead);
  H5F_info2_t info{};
  f.check(H5Fget_info2(f.id(), &info), "cannot read the file's format");
  const bool v3 = info.super.version >= 3;
  f.close();
  return v3;
}

Id File::space(const std::vector<hsize_t>& dims) const {
  return Id(
      check(H5Screate_simple(int(dims.size()), dims.data(), nullptr), "cannot create dataspace"),
      H5Sclose);
}

Id File::vlen_string() const {
  Id t(check(H5Tcopy(H5T_C_S1), "cannot create string type"), H5Tclose);
  check(H5Tset_size(t, H5T_VARIABLE), "cannot set string type");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "cannot set string type");
  return t;
}

void File::group(const std::string& name) {
  Id g(check(H5Gcreate2(file_, name.c_str(), lcpl_, H5P_DEFAULT, H5P_DEFAULT),
             "cannot create group " + name),
       H5Gclose);
}

namespace {
void write_attr(const File& f, hid_t file, const std::string& obj, const char* name, hid_t ftype,
                hid_t mtype, hid_t space, const void* buf) {
  const std::string what = fmt::format("cannot write attribute {} of {}", name, obj);
  Id o(f.check(H5Oopen(file, obj.c_str(), H5P_DEFAULT), what), H5Oclose);
  Id a(f.check(H5Acreate2(o, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
  f.check(H5Awrite(a, mtype, buf), what);
}
}  // namespace

void File::attr(const std::string& obj, const char* name, const std::vector<std::int32_t>& v) {
  Id s = space({v.size()});
  write_attr(*this, file_, obj, name, H5T_STD_I32LE, H5T_NATIVE_INT32, s, v.data());
}

void File::attr(const std::string& obj, const char* name, const std::vector<std::string>& v,
                bool scalar) {
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  Id t = vlen_string();
  Id s = scalar ? Id(check(H5Screate(H5S_SCALAR), "cannot create dataspace"), H5Sclose)
                : space({v.size()});
  write_attr(*this, file_, obj, name, t, t, s, p.data());
}

void File::scalar_attr_raw(const std::string& obj, const char* name, hid_t ftype, hid_t mtype,
                           const void* v) {
  Id s(check(H5Screate(H5S_SCALAR), "cannot create dataspace"), H5Sclose);
  write_attr(*this, file_, obj, name, ftype, mtype, s, v);
}

void File::delete_attr(const std::string& obj, const char* name) {
  check(H5Adelete_by_name(file_, obj.c_str(), name, H5P_DEFAULT),
        fmt::format("cannot delete attribute {} of {}", name, obj));
}

std::string File::read_attr(const std::string& obj, const char* name) const {
  const std::string what = fmt::format("cannot read attribute {} of {}", name, obj);
  Id o(check(H5Oopen(file_, obj.c_str(), H5P_DEFAULT), what), H5Oclose);
  Id a(check(H5Aopen(o, name, H5P_DEFAULT), what), H5Aclose);
  Id t = vlen_string();
  char* s = nullptr;
  check(H5Aread(a, t, &s), what);
  std::string out = s ? s : "";
  H5free_memory(s);
  return out;
}

void File::fixed_raw(const std::string& name, hid_t ftype, hid_t mtype,
                     const std::vector<hsize_t>& dims, const void* data) {
  Id s = space(dims);
  bool empty = dims.empty();
  for (hsize_t n : dims) empty = empty || n == 0;
  // One chunk holding it all (a chunk cannot have a zero-length axis).
  Id p = empty ? Id(check(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list"), H5Pclose)
               : chunked(*this, dims);
  Id d(check(H5Dcreate2(file_, name.c_str(), ftype, s, lcpl_, p, H5P_DEFAULT),
             "cannot create dataset " + name),
       H5Dclose);
  if (data) check(H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write " + name);
}

void File::extendible_raw(const std::string& name, hid_t ftype, const std::vector<hsize_t>& inner,
                          hsize_t chunk) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, ch{chunk};
  for (hsize_t n : inner) {
    dims.push_back(n);
    max.push_back(n > 0 ? n : H5S_UNLIMITED);  // a chunk cannot have a zero-length axis
    ch.push_back(n > 0 ? n : 1);
  }
  Id s(
      check(H5Screate_simple(int(dims.size()), dims.data(), max.data()), "cannot create dataspace"),
      H5Sclose);
  Id p = chunked(*this, ch);
  Id d(check(H5Dcreate2(file_, name.c_str(), ftype, s, lcpl_, p, H5P_DEFAULT),
             "cannot create dataset " + name),
       H5Dclose);
}

Id File::dopen(const std::string& name) const {
  return Id(check(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name),
            H5Dclose);
}

std::vector<hsize_t> File::dims(const std::string& name) const {
  Id d = dopen(name);
  Id s(check(H5Dget_space(d), "cannot get dataspace of " + name), H5Sclose);
  const int rank = check(H5Sget_simple_extent_ndims(s), "cannot get rank of " + name);
  if (rank < 1) error(name + " is not an array");
  std::vector<hsize_t> dm(rank);
  check(H5Sget_simple_extent_dims(s, dm.data(), nullptr), "cannot get shape of " + name);
  return dm;
}

std::vector<hsize_t> File::checked_dims(const std::string& name, hsize_t start,
                                        hsize_t rows) const {
  std::vector<hsize_t> dm = dims(name);
  if (start + rows > dm[0])
    error(fmt::format("{}: rows {} to {} asked, {} held", name, start, start + rows, dm[0]));
  return dm;
}

hsize_t File::row_size(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (std::size_t i = 1; i < dims.size(); ++i) n *= dims[i];
  return n;
}

void File::resize(const std::string& name, hsize_t rows) {
  std::vector<hsize_t> dm = dims(name);
  dm[0] = rows;
  Id d = dopen(name);
  check(H5Dset_extent(d, dm.data()), "cannot resize " + name);
  check(d.close(), "cannot resize " + name);
}

void File::append_raw(const std::string& name, hid_t mtype, const void* data, std::size_t values,
                      hsize_t rows) {
  std::vector<hsize_t> dm = dims(name);
  if (values != rows * row_size(dm))
    error(fmt::format("{}: {} values for {} rows of {}", name, values, rows, row_size(dm)));
  if (rows == 0) return;
  const hsize_t start = dm[0];
  resize(name, start + rows);
  Selection s = select(name, start, rows);
  check(H5Dwrite(s.dataset, mtype, s.memory, s.file, H5P_DEFAULT, data), "cannot write " + name);
  // H5Dwrite may only fill the chunk cache; closing the dataset writes the chunks, and its
  // failure (a full disk) must not pass unseen as it would in a destructor.
  check(s.dataset.close(), "cannot write " + name);
}

File::Selection File::select(const std::string& name, hsize_t start, hsize_t rows) const {
  Id d = dopen(name);
  Id fsp(check(H5Dget_space(d), "cannot get dataspace of " + name), H5Sclose);
  std::vector<hsize_t> dm(check(H5Sget_simple_extent_ndims(fsp), "cannot get rank of " + name));
  check(H5Sget_simple_extent_dims(fsp, dm.data(), nullptr), "cannot get shape of " + name);
  std::vector<hsize_t> off(dm.size(), 0);
  off[0] = start;
  dm[0] = rows;
  check(H5Sselect_hyperslab(fsp, H5S_SELECT_SET, off.data(), nullptr, dm.data(), nullptr),
        "cannot select rows of " + name);
  return {std::move(d), std::move(fsp), space(dm)};
}

void File::read_raw(const std::string& name, hid_t mtype, hsize_t start, hsize_t rows,
                    void* buf) const {
  const Selection s = select(name, start, rows);
  check(H5Dread(s.dataset, mtype, s.memory, s.file, H5P_DEFAULT, buf), "cannot read " + name);
}

void commit(const std::string& path, const std::string& tmp) {
  sync(path, tmp, false);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail(path, fmt::format("cannot rename {} over it: {}", tmp, ec.message()));
  const fs::path parent = fs::path(path).parent_path();
  sync(path, parent.empty() ? "." : parent.string(), true);
}

TmpGuard::~TmpGuard() {
  std::error_code ec;
  if (!keep) fs::remove(tmp, ec);
}

void copy_file(const std::string& path, const std::string& tmp) {
  std::error_code ec;
  fs::copy_file(path, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) fail(path, fmt::format("cannot copy to {}: {}", tmp, ec.message()));
}

}  // namespace wetsim::h5
