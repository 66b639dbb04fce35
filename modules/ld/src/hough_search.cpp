// Coarse-to-fine search of p in the Hough space (params.fastSearch), an opt-in shortcut of
// Algorithm 1's exhaustive loop over p.
#include "improved_hough.hpp"

namespace cv {
namespace ld {
namespace detail {

void coarseToFineSearch(const HoughInput&, const std::vector<double>& grid, const EstimationParams& params,
                        std::vector<double>& scores, std::vector<std::vector<HoughLine>>&,
                        const std::function<void(const std::vector<int>&)>& scoreGridIndices)
{
    const int count = (int)grid.size();
    // The score of Figure 1 varies slowly with p: a stride of about 0.5 in p finds the hill, then
    // every grid value within one stride of the best coarse value is scored.
    const int stride = std::max(1, (int)std::lround(0.5 / params.pStep));
    std::vector<int> coarse;
    for (int i = 0; i < count; i += stride)
        coarse.push_back(i);
    if (coarse.back() != count - 1)
        coarse.push_back(count - 1);
    scoreGridIndices(coarse);
    int best = coarse[0];
    for (int i : coarse)
        if (scores[i] > scores[best])
            best = i;
    std::vector<int> fine;
    for (int i = std::max(0, best - stride + 1); i <= std::min(count - 1, best + stride - 1); ++i)
        if (std::isnan(scores[i]))
            fine.push_back(i);
    if (!fine.empty())
        scoreGridIndices(fine);
}

} // namespace detail
} // namespace ld
} // namespace cv
