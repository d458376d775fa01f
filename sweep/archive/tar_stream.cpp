#include "archive/tar_stream.h"

#include <archive.h>
#include <archive_entry.h>
#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

#include "archive/archive_error.h"
#include "archive/sha256.h"

namespace wetsweep {
namespace {

constexpr std::size_t kBlock = 1 << 16;

std::string why(::archive* a) {
  const char* s = archive_error_string(a);
  return s ? s : "unknown libarchive error";
}

struct EntryDeleter {
  void operator()(archive_entry* e) const { archive_entry_free(e); }
};

}  // namespace

TarWriter::TarWriter(int fd, std::string path) : a_(archive_write_new()), path_(std::move(path)) {
  if (!a_) throw ArchiveError(path_ + ": cannot start an archive (libarchive)");
  const auto check = [&](int rc, const char* what) {
    if (rc != ARCHIVE_OK) {
      const std::string msg = fmt::format("{}: {}: {}", path_, what, why(a_));
      archive_write_free(a_);
      a_ = nullptr;
      throw ArchiveError(msg);
    }
  };
  check(archive_write_set_format_pax_restricted(a_), "cannot choose the pax tar format");
  check(archive_write_add_filter_zstd(a_), "cannot add zstd compression");
  check(archive_write_set_filter_option(a_, "zstd", "compression-level", "3"),
        "cannot set the zstd level");
  // Whole blocks of 64 KiB to the file, and no padding of the last one beyond the tar's own.
  check(archive_write_set_bytes_per_block(a_, static_cast<int>(kBlock)), "cannot set the block size");
  check(archive_write_set_bytes_in_last_block(a_, 1), "cannot set the last block");
  check(archive_write_open_fd(a_, fd), "cannot open for writing");
}

TarWriter::~TarWriter() {
  if (a_) archive_write_free(a_);  // after a failure: the caller removes the file
}

void TarWriter::header(const std::string& name, std::uint64_t size, std::int64_t mtime_s,
                       long mtime_ns) {
  std::unique_ptr<archive_entry, EntryDeleter> e(archive_entry_new());
  archive_entry_set_pathname(e.get(), name.c_str());
  archive_entry_set_filetype(e.get(), AE_IFREG);
  archive_entry_set_perm(e.get(), 0644);
  archive_entry_set_size(e.get(), static_cast<la_int64_t>(size));
  archive_entry_set_mtime(e.get(), mtime_s, mtime_ns);
  if (archive_write_header(a_, e.get()) != ARCHIVE_OK)
    throw ArchiveError(fmt::format("{}: cannot write the header of {}: {}", path_, name, why(a_)));
}

void TarWriter::data(const std::string& name, const void* p, std::size_t n) {
  if (n == 0) return;
  const la_ssize_t w = archive_write_data(a_, p, n);
  if (w < 0 || static_cast<std::size_t>(w) != n)
    throw ArchiveError(fmt::format("{}: cannot write {}: {}", path_, name, why(a_)));
}

EntryDigest TarWriter::add_file(const std::string& name, const std::string& source,
                                std::uint64_t size, std::int64_t mtime_s, long mtime_ns) {
  std::ifstream in(source, std::ios::binary);
  if (!in) throw ArchiveError(fmt::format("{}: cannot read: {}", source, std::strerror(errno)));
  header(name, size, mtime_s, mtime_ns);
  Sha256 h;
  std::array<char, kBlock> buf{};
  std::uint64_t left = size;
  while (left > 0) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(left, buf.size()));
    in.read(buf.data(), static_cast<std::streamsize>(want));
    if (static_cast<std::size_t>(in.gcount()) != want)
      throw ArchiveError(fmt::format("{}: shorter than its {} bytes while archived", source, size));
    h.add(buf.data(), want);
    data(name, buf.data(), want);
    left -= want;
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw ArchiveError(fmt::format("{}: longer than its {} bytes while archived", source, size));
  return {size, h.hex()};
}

EntryDigest TarWriter::add_bytes(const std::string& name, std::string_view bytes) {
  header(name, bytes.size(), 0, 0);
  data(name, bytes.data(), bytes.size());
  Sha256 h;
  h.add(bytes.data(), bytes.size());
  return {bytes.size(), h.hex()};
}

void TarWriter::finish() {
  if (archive_write_close(a_) != ARCHIVE_OK)
    throw ArchiveError(fmt::format("{}: cannot finish the archive: {}", path_, why(a_)));
}

TarReader::TarReader(const std::string& path) : a_(archive_read_new()), path_(path) {
  if (!a_) throw ArchiveError(path_ + ": cannot start reading (libarchive)");
  // Only what the writer makes: zstd over tar. Anything else is not an archive of ours.
  if (archive_read_support_filter_zstd(a_) != ARCHIVE_OK ||
      archive_read_support_format_tar(a_) != ARCHIVE_OK ||
      archive_read_open_filename(a_, path.c_str(), kBlock) != ARCHIVE_OK) {
    const std::string msg = fmt::format("{}: cannot open as a wetsweep archive: {}", path_, why(a_));
    archive_read_free(a_);
    a_ = nullptr;
    throw ArchiveError(msg);
  }
}

TarReader::~TarReader() {
  if (a_) archive_read_free(a_);
}

bool TarReader::next(TarEntry& entry) {
  archive_entry* e = nullptr;
  const int rc = archive_read_next_header(a_, &e);
  if (rc == ARCHIVE_EOF) return false;
  // A warning too: a header libarchive had to guess at is not one we wrote.
  if (rc != ARCHIVE_OK) {
    throw ArchiveError(fmt::format("{}: damaged or truncated after entry {}: {}", path_,
                                   current_.empty() ? "(none)" : current_, why(a_)));
  }
  const char* name = archive_entry_pathname(e);
  entry.name = name ? name : "";
  entry.regular = archive_entry_filetype(e) == AE_IFREG && archive_entry_hardlink(e) == nullptr &&
                  archive_entry_symlink(e) == nullptr;
  entry.size = archive_entry_size_is_set(e) ? archive_entry_size(e) : -1;
  entry.mtime_s = archive_entry_mtime(e);
  entry.mtime_ns = archive_entry_mtime_nsec(e);
  current_ = entry.name;
  return true;
}

EntryDigest TarReader::read(const std::function<void(const char*, std::size_t)>& sink) {
  std::array<char, kBlock> buf{};
  Sha256 h;
  EntryDigest d;
  for (;;) {
    const la_ssize_t n = archive_read_data(a_, buf.data(), buf.size());
    if (n == 0) break;
    if (n < 0) {
      throw ArchiveError(
          fmt::format("{}: entry {} is damaged or truncated: {}", path_, current_, why(a_)));
    }
    h.add(buf.data(), static_cast<std::size_t>(n));
    sink(buf.data(), static_cast<std::size_t>(n));
    d.size += static_cast<std::uint64_t>(n);
  }
  d.sha256 = h.hex();
  return d;
}

}  // namespace wetsweep
