#include "tools/packing_writers.h"

#include <stdexcept>

namespace wetsim {

namespace fs = std::filesystem;

const char* species_name(std::int32_t code) { return code == 0 ? "small" : "large"; }

CheckedTextFile::CheckedTextFile(fs::path path) : path_(std::move(path)), out_(path_) {
  if (!out_) throw std::runtime_error(path_.string() + ": cannot create");
}

void CheckedTextFile::write(const std::string& text) {
  out_ << text;
  if (!out_) throw std::runtime_error(path_.string() + ": cannot write (disk full?)");
}

void CheckedTextFile::close() {
  out_.close();
  if (!out_) throw std::runtime_error(path_.string() + ": cannot write (disk full?)");
}

}  // namespace wetsim
