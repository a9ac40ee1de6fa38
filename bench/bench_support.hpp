// Helpers of the benchmarks: peak resident memory of this process.
#pragma once

#include <sys/resource.h>

namespace spinflex::bench {

inline double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;
}

} // namespace spinflex::bench
