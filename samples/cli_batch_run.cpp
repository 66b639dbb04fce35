// Several inputs of ld_correct at once (see cli_batch_run.hpp).
#include "cli_batch_run.hpp"

namespace ld_cli {

using namespace cv;

void forEachInput(const Options& o, size_t n, const std::function<void(size_t)>& body)
{
    if (n <= 1 || o.jobs == 1)
    {
        for (size_t i = 0; i < n; ++i)
            body(i);
        return;
    }
    const int threadsBefore = getNumThreads();
    if (o.jobs > 0)
        setNumThreads(o.jobs);
    parallel_for_(Range(0, (int)n), [&](const Range& range) {
        for (int i = range.start; i < range.end; ++i)
            body((size_t)i);
    }, (double)n);
    setNumThreads(threadsBefore);
}

} // namespace ld_cli
