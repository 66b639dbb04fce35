// Memory for the image-sized buffers of stage 1, backed by transparent huge pages where the
// system offers them.
#include "precomp.hpp"

#include <cstdlib>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace cv {
namespace ld {
namespace detail {

namespace {

/* Stage 1 of a 24 MP photograph fills three fresh image-sized float buffers (96 MB each) and two
byte ones. Taken from malloc, each is mapped in 4 KiB pages on first touch, and in a virtual
machine a page fault is expensive: a quarter of a profile of stage 1 at 24 MP was the kernel's
(page faults and the clearing of pages), and with huge pages stage 1 took 342 ms instead of 412
(measured when it still had five float buffers). Debian
enables transparent huge pages on request only (madvise), so this allocator asks for them: 2 MiB
pages mean 512 times fewer faults. Buffers under kMinBytes, or a Mat over user data, take
OpenCV's default allocator. The contents and layout of the Mat are those of the default one. */
const size_t kHugePage = size_t(2) << 20;
const size_t kMinBytes = size_t(4) << 20;

class LargeBufferAllocator : public MatAllocator
{
public:
    UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, AccessFlag flags,
                       UMatUsageFlags usage) const override
    {
        size_t total = CV_ELEM_SIZE(type);
        for (int i = 0; i < dims; ++i)
            total *= (size_t)sizes[i];
        if (data || total < kMinBytes)
            return Mat::getDefaultAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
        // Whole huge pages: the tail of the last one would be small pages otherwise.
        const size_t rounded = (total + kHugePage - 1) / kHugePage * kHugePage;
        void* p = nullptr;
        if (posix_memalign(&p, kHugePage, rounded) != 0 || !p)
            CV_Error_(Error::StsNoMem, ("failed to allocate %zu bytes for an image buffer", total));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without it the pages are small, not wrong
#endif
        // Continuous, as the default allocator lays a Mat out.
        size_t s = CV_ELEM_SIZE(type);
        for (int i = dims - 1; i >= 0; --i)
        {
            step[i] = s;
            s *= (size_t)sizes[i];
        }
        UMatData* u = new UMatData(this);
        u->data = u->origdata = static_cast<uchar*>(p);
        u->size = total;
        return u;
    }

    bool allocate(UMatData* u, AccessFlag, UMatUsageFlags) const override { return u != nullptr; }

    void deallocate(UMatData* u) const override
    {
        if (!u)
            return;
        CV_Assert(u->urefcount == 0 && u->refcount == 0);
        std::free(u->origdata);
        delete u;
    }
};

} // namespace

MatAllocator* largeBufferAllocator()
{
    static LargeBufferAllocator allocator;
    return &allocator;
}

Mat largeBuffer(Size size, int type)
{
    Mat m;
    m.allocator = largeBufferAllocator();
    m.create(size, type);
    return m;
}

} // namespace detail
} // namespace ld
} // namespace cv
