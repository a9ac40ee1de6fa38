#include "core/process_memory.hpp"

#include <algorithm>
#include <cstdio>
#include <sys/resource.h>
#include <unistd.h>

namespace spinflex {

std::size_t current_resident_bytes() {
    std::FILE* file = std::fopen("/proc/self/statm", "r");
    if (!file) return 0;
    unsigned long total_pages = 0, resident_pages = 0;
    const int read = std::fscanf(file, "%lu %lu", &total_pages, &resident_pages);
    std::fclose(file);
    if (read != 2) return 0;
    return std::size_t(resident_pages) * std::size_t(sysconf(_SC_PAGESIZE));
}

// The kernel's high-water mark lags the resident set by its batched page counters (tens of
// pages): the peak is at least what is resident now.
std::size_t peak_resident_bytes() {
    rusage usage{};
    const std::size_t recorded =
        getrusage(RUSAGE_SELF, &usage) == 0 ? std::size_t(usage.ru_maxrss) * 1024 : 0; // KB
    return std::max(recorded, current_resident_bytes());
}

} // namespace spinflex
