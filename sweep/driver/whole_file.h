// A file written whole or not at all: a temporary file beside it (hidden, so that a reader
// listing the folder skips it), then rename. A driver killed mid-write, or a full disk, leaves
// the old file; the failure is an ExecutorError naming the file.
#pragma once

#include <filesystem>
#include <string>

namespace wetsweep {

void write_whole_file(const std::filesystem::path& path, const std::string& text);

}  // namespace wetsweep
