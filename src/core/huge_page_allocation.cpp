// Large arrays on transparent huge pages (linked as objects into the spinflex executable,
// the unit tests and the benchmarks: from a static library the replacement of operator
// new would not be sure to be linked).
//
// Why: a fine-mesh run touches about a gigabyte per rank for the first time during its
// set-up (the stencil coefficients alone are 0.8 KB per cell), and on 4 KB pages every
// page is a fault: on this project's virtual machines about a third of the fine missile's
// set-up and of its output writes was page faults (perf). On a system whose transparent
// huge pages are "madvise" (Debian's default) memory is given in 2 MB pages only where the
// program asks, so operator new asks for every allocation of 8 MB or more: the
// 2 MB-aligned part of the block is advised MADV_HUGEPAGE. Smaller blocks come from
// malloc's reused heap and gain nothing. The block is still malloc's, freed by the
// standard operator delete (free). Where huge pages are "never" the advice is ignored.
#include <cstdint>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace {

constexpr std::size_t huge_page_bytes = std::size_t(2) << 20;
constexpr std::size_t advised_from_bytes = std::size_t(8) << 20;

void advise_huge_pages(void* block, std::size_t size) {
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(block);
    const std::uintptr_t begin = (start + huge_page_bytes - 1) & ~(huge_page_bytes - 1);
    const std::uintptr_t end = (start + size) & ~(huge_page_bytes - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

} // namespace

void* operator new(std::size_t size) {
    for (;;) {
        if (void* block = std::malloc(size == 0 ? 1 : size)) {
            if (size >= advised_from_bytes) advise_huge_pages(block, size);
            return block;
        }
        const std::new_handler handler = std::get_new_handler();
        if (!handler) throw std::bad_alloc();
        handler();
    }
}
