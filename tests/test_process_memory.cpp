// The process's memory as the run's log reports it, and the huge-page advice of large
// arrays (src/core/huge_page_allocation.cpp, linked into this test binary as into spinflex).
#include "core/process_memory.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace spinflex;

namespace {

// The VmFlags of the mapping of /proc/self/smaps that holds the address ("" if none).
std::string mapping_flags(const void* address) {
    const auto target = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t begin = 0, end = 0;
        char dash = 0;
        std::istringstream range(line);
        if (range >> std::hex >> begin >> dash >> end && dash == '-' &&
            line.find(':') > line.find(' ')) {
            inside = begin <= target && target < end;
            continue;
        }
        if (inside && line.rfind("VmFlags:", 0) == 0) return line;
    }
    return "";
}

std::string huge_page_mode() {
    std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string text;
    std::getline(file, text);
    return text;
}

} // namespace

// 64 MB touched page by page must raise the peak by at least 60 MB (what is resident
// before may already be counted in the peak, hence the peak after the touch is compared
// with the current size before it plus the block).
TEST(ProcessMemory, ThePeakFollowsTheMemoryTouched) {
    const std::size_t before = current_resident_bytes();
    ASSERT_GT(before, 0u);
    const std::size_t block = std::size_t(64) << 20;
    std::vector<char> memory(block, 1);
    ASSERT_EQ(memory[block / 2], 1); // (and the block is used: its allocation stays)
    EXPECT_GE(current_resident_bytes(), before + block - (std::size_t(4) << 20));
    EXPECT_GE(peak_resident_bytes(), before + block - (std::size_t(4) << 20));
    EXPECT_GE(peak_resident_bytes(), current_resident_bytes());
}

// A block of 8 MB or more is advised for huge pages ("hg" in the kernel's flags of its
// mapping); a small one is not. Where the kernel's transparent huge pages are off, the
// advice is not made visible: the test is skipped.
TEST(HugePageAllocation, LargeArraysAreAdvisedAndSmallOnesAreNot) {
    if (huge_page_mode().empty() || huge_page_mode().find("[never]") != std::string::npos)
        GTEST_SKIP() << "transparent huge pages are off on this system";
    std::vector<double> large(std::size_t(16) << 20, 1.0); // 128 MB
    const std::string flags = mapping_flags(large.data() + large.size() / 2);
    ASSERT_FALSE(flags.empty());
    EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
    std::vector<double> small(1000, 1.0);
    EXPECT_EQ(mapping_flags(small.data()).find(" hg"), std::string::npos);
}
