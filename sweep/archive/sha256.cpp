#include "archive/sha256.h"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "archive/archive_error.h"

namespace wetsweep {

struct Sha256::Impl {
  EVP_MD_CTX* ctx = nullptr;
};

Sha256::Sha256() : impl_(std::make_unique<Impl>()) {
  impl_->ctx = EVP_MD_CTX_new();
  if (!impl_->ctx || EVP_DigestInit_ex(impl_->ctx, EVP_sha256(), nullptr) != 1)
    throw ArchiveError("cannot start a SHA-256 digest (libcrypto)");
}

Sha256::~Sha256() { EVP_MD_CTX_free(impl_->ctx); }

void Sha256::add(const void* data, std::size_t n) {
  if (n > 0 && EVP_DigestUpdate(impl_->ctx, data, n) != 1)
    throw ArchiveError("SHA-256 digest failed (libcrypto)");
}

std::string Sha256::hex() {
  std::array<unsigned char, EVP_MAX_MD_SIZE> d{};
  unsigned int n = 0;
  if (EVP_DigestFinal_ex(impl_->ctx, d.data(), &n) != 1)
    throw ArchiveError("SHA-256 digest failed (libcrypto)");
  std::string out;
  for (unsigned int i = 0; i < n; ++i) out += fmt::format("{:02x}", d[i]);
  return out;
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ArchiveError(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
  Sha256 h;
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    h.add(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ArchiveError(fmt::format("{}: read error", path));
  return h.hex();
}

}  // namespace wetsweep
