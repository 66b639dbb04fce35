// Stage 4: making the maps and undistorting a frame with them.
#include "perf_precomp.hpp"

namespace opencv_test {
namespace {

typedef tuple<Size, int> SizeAndMapType;
typedef TestBaseWithParam<SizeAndMapType> UndistortSize;
#define LD_PERF_MAPS Combine(Values(Size(1072, 712), Size(1920, 1080)), Values(CV_32FC1, CV_16SC2))

PERF_TEST_P(UndistortSize, Stage4_InitMap, LD_PERF_MAPS)
{
    const Size size = get<0>(GetParam());
    const int type = get<1>(GetParam());
    const DivisionModel model = DivisionModel::fromP(1.5, size);
    Mat map1, map2;
    TEST_CYCLE() initUndistortDivisionMap(model, size, type, map1, map2);
    SANITY_CHECK_NOTHING();
}

PERF_TEST_P(UndistortSize, Stage4_Remap, LD_PERF_MAPS)
{
    const Size size = get<0>(GetParam());
    const int type = get<1>(GetParam());
    const Mat frame = perfScene(size);
    Mat map1, map2, dst;
    initUndistortDivisionMap(DivisionModel::fromP(1.5, size), size, type, map1, map2);
    TEST_CYCLE() remap(frame, dst, map1, map2, INTER_LINEAR, BORDER_CONSTANT);
    SANITY_CHECK_NOTHING();
}

} // namespace
} // namespace opencv_test
