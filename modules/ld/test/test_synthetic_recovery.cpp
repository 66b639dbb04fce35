// The whole estimate on synthetic photographs with a known distortion: the recovered p must be
// within 0.01 of the truth at the paper's default parameters.
#include "test_precomp.hpp"
#include "test_scene_case.hpp"

namespace opencv_test {
namespace {

using RecoveryCase = ld_test::SceneCase;

class SyntheticRecovery : public ::testing::TestWithParam<RecoveryCase>
{
};

TEST_P(SyntheticRecovery, RecoversPWithinOneHundredth)
{
    const RecoveryCase c = GetParam();
    DivisionModel truth;
    const Mat image = ld_test::renderScene(c, 1, truth);
    EstimationReport report;
    const DivisionModel model = estimateDivisionModel(image, EstimationParams(), &report);
    EXPECT_NEAR(report.p, c.p, 0.01) << c;
    EXPECT_NEAR(model.pForImage(c.size), report.p, 1e-12);
    EXPECT_NEAR(model.k1, truth.k1, 0.01 * std::abs(truth.k1) + 1e-9 / (c.size.area())) << c;
    EXPECT_EQ(model.center, truth.center);
    EXPECT_TRUE(report.linesFound);
    EXPECT_GE(report.numLines, 5);
    EXPECT_LE(report.error, report.error0 + 1e-12);
    // p0 is the grid value nearest the truth or its neighbour
    EXPECT_LE(std::abs(report.p0 - c.p), 0.15 + 1e-9) << c;
}

// Off the 0.1 grid of p on purpose, so the refinement has work to do. Sizes up to 1920x1080,
// all three kinds of scene (curved distractors included), Gaussian noise and JPEG artefacts.
INSTANTIATE_TEST_SUITE_P(Scenes, SyntheticRecovery,
                         ::testing::Values(RecoveryCase{ SCENE_FACADE, Size(640, 480), 0.13, 2.0, 0, false },
                                           RecoveryCase{ SCENE_FACADE, Size(800, 600), 0.37, 3.0, 90, false },
                                           RecoveryCase{ SCENE_CHECKERBOARD, Size(640, 480), 1.23, 2.0, 0, false },
                                           RecoveryCase{ SCENE_SEGMENTS, Size(800, 600), 0.81, 3.0, 90, false },
                                           RecoveryCase{ SCENE_FACADE, Size(1072, 712), 1.638, 2.0, 85, true },
                                           RecoveryCase{ SCENE_CHECKERBOARD, Size(1024, 768), 1.77, 0.0, 75, false },
                                           RecoveryCase{ SCENE_SEGMENTS, Size(1280, 720), 2.05, 2.0, 90, false },
                                           RecoveryCase{ SCENE_FACADE, Size(1280, 720), 2.44, 2.0, 80, false },
                                           RecoveryCase{ SCENE_CHECKERBOARD, Size(1920, 1080), 0.62, 3.0, 0, false },
                                           RecoveryCase{ SCENE_FACADE, Size(1920, 1080), 0.83, 3.0, 90, true }));

} // namespace
} // namespace opencv_test
