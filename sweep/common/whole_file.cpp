#include "common/whole_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>


namespace wetsweep {

namespace fs = std::filesystem;

void write_whole_file(const fs::path& path, const std::string& text) {
  const fs::path tmp =
      path.parent_path() / fmt::format(".{}.{}.tmp", path.filename().string(), ::getpid());
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw WholeFileError(fmt::format("{}: cannot write (disk full?)", path.string()));
    }
  }
  fs::rename(tmp, path);
}

}  // namespace wetsweep
