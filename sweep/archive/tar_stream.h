// A zstd-compressed POSIX tar (pax) written and read one entry at a time through libarchive,
// never whole in memory: each entry's bytes pass through a 64 KiB buffer and a SHA-256.
// zstd because the bulk of a study (HDF5 doubles, checkpoints) barely compresses with any
// codec, so speed decides: at its default level it compresses several times faster than gzip
// -6 and decompresses faster still, at a ratio no worse; xz would gain a few per cent for ten
// times the time. Every failure is an ArchiveError naming the archive and the entry.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

struct archive;

namespace wetsweep {

struct EntryDigest {
  std::uint64_t size = 0;
  std::string sha256;
};

class TarWriter {
 public:
  // Writes to the open file descriptor `fd` (not closed here), `path` naming it in messages.
  TarWriter(int fd, std::string path);
  ~TarWriter();
  TarWriter(const TarWriter&) = delete;
  TarWriter& operator=(const TarWriter&) = delete;
  // A regular file entry of `size` bytes read from `source` (a file); throws if the file
  // holds another number of bytes by the time it is read.
  EntryDigest add_file(const std::string& name, const std::string& source, std::uint64_t size,
                       std::int64_t mtime_s, long mtime_ns);
  EntryDigest add_bytes(const std::string& name, std::string_view bytes);
  void finish();  // writes the end of the archive and flushes the compressor

 private:
  void header(const std::string& name, std::uint64_t size, std::int64_t mtime_s, long mtime_ns);
  void data(const std::string& name, const void* p, std::size_t n);
  ::archive* a_ = nullptr;
  std::string path_;
};

// One entry as read: its name and type as the tar header says, its size as the header says.
struct TarEntry {
  std::string name;
  bool regular = false;  // a plain file (not a link, folder, device, ...)
  std::int64_t size = -1;  // -1: the header gives none
  std::int64_t mtime_s = 0;
  long mtime_ns = 0;
};

class TarReader {
 public:
  explicit TarReader(const std::string& path);
  ~TarReader();
  TarReader(const TarReader&) = delete;
  TarReader& operator=(const TarReader&) = delete;
  // The next entry's header; false at the archive's proper end.
  bool next(TarEntry& entry);
  // Streams the current entry's data to sink (in blocks) and returns its size and SHA-256.
  EntryDigest read(const std::function<void(const char*, std::size_t)>& sink);

 private:
  ::archive* a_ = nullptr;
  std::string path_, current_;
};

}  // namespace wetsweep
