// The error of every run.h5 operation; its message names the file and the reason. Its own
// header so that the HDF5 helpers (h5_util.h) and the run file (h5_run_file.h) share it
// without the low-level helpers including the high-level file.
#pragma once

#include <stdexcept>

namespace wetsim {

class H5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wetsim
