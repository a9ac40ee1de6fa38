// What the running process holds in memory, for the run's log: the peak resident set (the
// figure a cluster's scheduler and the "bytes per cell" budget are about) and the
// resident set now. Linux/POSIX; 0 where the system does not say.
#pragma once

#include <cstddef>

namespace spinflex {

std::size_t peak_resident_bytes();    // the high-water mark since the process started
std::size_t current_resident_bytes(); // resident now (/proc/self/statm)

} // namespace spinflex
