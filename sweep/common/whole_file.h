// A file written whole or not at all: a temporary file beside it (hidden, so that a reader
// listing the folder skips it), then rename. A driver killed mid-write, or a full disk, leaves
// the old file; the failure is a WholeFileError naming the file (the backends that write batch
// scripts and pilot files report it as their ExecutorError: driver/executor.h).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace wetsweep {

class WholeFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void write_whole_file(const std::filesystem::path& path, const std::string& text);

}  // namespace wetsweep
