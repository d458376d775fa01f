// The version of the H5MD specification that run.h5 follows: wetsim writes it into the file's
// h5md group, and wetsweep's archives name it in their manifest, so it is defined here once.
#pragma once

#include <cstdint>

namespace wetcontract {

inline constexpr std::int32_t kH5mdVersionMajor = 1;
inline constexpr std::int32_t kH5mdVersionMinor = 1;

}  // namespace wetcontract
