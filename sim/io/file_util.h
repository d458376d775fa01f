// Durable file writes: write to NAME.tmp, fsync, rename over NAME, fsync the folder, so a
// reader sees either the old or the new content, never a torn file.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace wetsim {

class IoError : public std::runtime_error {  // message names the file and the reason
 public:
  using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::string& path, const void* data, std::size_t size);
void write_file_atomically(const std::string& path, const std::string& text);
void fsync_path(const std::string& path);  // a file or a folder
std::vector<unsigned char> read_file(const std::string& path);
std::string read_text_file(const std::string& path);
std::string parent_dir(const std::string& path);

}  // namespace wetsim
