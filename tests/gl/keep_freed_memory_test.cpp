#include "vitrum/context.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace vitrum {
namespace {

// After keepFreedMemory a block of some MiB comes from the heap, not from a mapping of its own,
// and once freed it stays there, free, instead of going back to the kernel: the next scene
// llvmpipe bins reuses it without faulting pages in.
TEST(KeepFreedMemory, FreedBlocksOfSomeMiBStayInTheHeap) {
#if !defined(__GLIBC__) || defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "glibc's own allocator only (AddressSanitizer has its own)";
#else
    keepFreedMemory();
    constexpr std::size_t kBlock = std::size_t{24} << 20; // below the mmap threshold, 32 MiB
    const struct mallinfo2 before = mallinfo2();
    auto* block = static_cast<volatile char*>(std::malloc(kBlock));
    ASSERT_NE(block, nullptr);
    block[0] = 1;
    block[kBlock - 1] = 1;
    EXPECT_EQ(mallinfo2().hblks, before.hblks); // no mapping of its own
    std::free(const_cast<char*>(block));
    EXPECT_GE(mallinfo2().fordblks, kBlock); // kept in the heap, free
#endif
}

} // namespace
} // namespace vitrum
