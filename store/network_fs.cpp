// SQLite's locking (POSIX advisory locks, and in WAL mode a shared-memory index) is broken or
// silently absent on network and FUSE file systems, and a corrupted store loses a study's
// bookkeeping. So the store refuses them, judged by the statfs magic of the folder that holds
// (or will hold) the database file: the file itself may not exist yet.
#include <sys/vfs.h>

#include <cstdint>
#include <filesystem>

#include "run_store.h"

namespace wetstore {
namespace {

struct NetworkFs {
  std::uint32_t magic;
  const char* name;
};

// From linux/magic.h and the file systems' own sources (not all are in linux/magic.h).
constexpr NetworkFs kNetworkFs[] = {
    {0x6969, "NFS"},      {0x517B, "SMB"},        {0xFF534D42, "CIFS"}, {0xFE534D42, "SMB2"},
    {0x65735546, "FUSE"}, {0x0BD00BD0, "Lustre"}, {0x47504653, "GPFS"}, {0x00C36400, "Ceph"},
    {0x01021997, "9P"},   {0x5346414F, "AFS"},    {0x73757245, "Coda"}, {0x564c, "NCP"},
};

}  // namespace

bool on_network_file_system(const std::string& path, std::string* fs_name) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  struct statfs st {};
  // A folder that cannot be examined (missing, no permission) is not called remote here:
  // opening the database there fails next with SQLite's own message naming the file.
  if (::statfs(folder.c_str(), &st) != 0) return false;
  // f_type is a signed word of platform width; the magics are 32-bit patterns.
  const auto magic = static_cast<std::uint32_t>(st.f_type);
  for (const NetworkFs& fs : kNetworkFs) {
    if (fs.magic == magic) {
      if (fs_name) *fs_name = fs.name;
      return true;
    }
  }
  return false;
}

}  // namespace wetstore
