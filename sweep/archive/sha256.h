// SHA-256 of a stream of bytes (OpenSSL's libcrypto), as the archive's manifest records it: a
// checksum a study's files keep from one machine to the next, where FNV-1a (contract/fnv_hash.h)
// guards a file against bit rot on one disk.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace wetsweep {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void add(const void* data, std::size_t n);
  std::string hex();  // the digest, 64 lowercase hex digits; the hasher is spent after it

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The SHA-256 of a whole file, read in blocks; throws ArchiveError naming it.
std::string sha256_of_file(const std::string& path);

}  // namespace wetsweep
