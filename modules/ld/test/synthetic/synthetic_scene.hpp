// The synthetic scene renderer: straight edges seen through a division-model lens with a known
// model, the ground truth of the tests, the benchmarks and `ld_correct --demo`. Test scaffolding,
// as calib3d keeps its chessboard generator in its tests: the static library ld_synthetic
// (modules/ld/test/synthetic), never part of the ld library, its headers or its installation.
#ifndef LD_SYNTHETIC_SCENE_HPP
#define LD_SYNTHETIC_SCENE_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>

namespace cv {
namespace ld {

//! What renderDistortedScene() draws.
enum SceneKind
{
    /** Building fronts side by side: walls, rows of windows (some framed), floor slabs and a few
    larger blocks; long horizontal and vertical edges, like the paper's own example. */
    SCENE_FACADE       = 0,
    //! A checkerboard, slightly rotated (the angle and phase depend on the seed).
    SCENE_CHECKERBOARD = 1,
    //! Random thick straight segments (10-18 px wide where they are drawn) on a plain background.
    SCENE_SEGMENTS     = 2
};

/** @brief What renderDistortedScene() renders: the scene, the lens, the sensor's imperfections.

Sizes and widths of the scene are in pixels of the distorted image near the distortion centre,
where the model is close to the identity; the scene scales with min(width, height).
*/
struct SyntheticSceneParams
{
    //! SCENE_FACADE, 640x480, p = 1, image centre, k2 = 0, no noise, no JPEG, curved
    //! distractors on, seed 1, gray.
    SyntheticSceneParams();
    //! The scene most tests and benchmarks render: these five, the rest at the defaults above.
    SyntheticSceneParams(int kind, Size size, double p, double noiseSigma = 0.0, int seed = 1);

    int kind;        //!< a SceneKind (SCENE_FACADE)
    Size size;       //!< size of the distorted image, 8x8 to 8000x8000 (640x480)
    /** Normalised distortion p of the division model (Equations 5-6 of the paper), > -0.5.
    p > 0 is barrel distortion, p < 0 pincushion. (1.0) */
    double p;
    /** Distortion centre, in pixels of the distorted image. (-1,-1), the default, means the image
    centre ((w-1)/2, (h-1)/2). */
    Point2d center;
    /** Second coefficient of the division model, added to the k1 that p gives (0). The resulting
    model must stay one-to-one on the image (DivisionModel::isOneToOne). */
    double k2;
    double noiseSigma;  //!< standard deviation of additive Gaussian noise, grey levels (0)
    int jpegQuality;    //!< 0: none; 1-100: JPEG encode/decode round trip at this quality (0)
    /** Adds circles, ellipses and elliptic arcs, whose edges are not straight lines, to every kind
    of scene: many of them among the segments, a few round windows and arches on the facades, a
    few rings on the checkerboard. (true) */
    bool curvedDistractors;
    int seed;           //!< seed of the scene layout and of the noise (1)
    bool color;         //!< true: 3-channel BGR; false: 8-bit gray (false)
};

/** @brief Renders a synthetic scene of straight edges as seen through a lens with the division
model distortion that @p params describe.

The scene is drawn in the undistorted (corrected) plane, so its straight edges are exact straight
lines there, and the image is warped by the model: the returned image D satisfies
D(x) = Scene(model.undistortPoint(x)) for every pixel x, each pixel being the average of 3x3
samples. Correcting D with @p model therefore straightens the scene's lines, and
model.distortPoint() of a point on a scene line lands on the rendered, curved edge.

The scene covers the whole corrected extent of the frame (for p > 0 it is up to 1 + p times
larger than the image), so straight edges reach every corner of D. For a given seed, the facade
and checkerboard layouts do not depend on p, the centre or k2 (only on the size), so a sequence
of renders shows one scene through different lenses; the segments are spread evenly over the
distorted image, hence depend on the model too.

The scene is rasterised with exact anti-aliasing on an 8-bit canvas of at most 64 MB; where the
corrected extent is larger than that at one canvas pixel per corrected pixel (e.g. 1920x1080 in
colour with p = 2.5: 0.93 canvas pixel per corrected pixel; 8000x8000 gray with p = 2.5: 0.29), the
canvas is coarser, which blurs edges by the inverse of that ratio without moving them. Where the
lens compresses the scene more than 3 times (the far corners once p > 1), the 3x3 samples of a
pixel place an edge to about 1/6 pixel across it.

After the warp, Gaussian noise (params.noiseSigma) is added and saturated to [0, 255], then the
image optionally goes through JPEG (params.jpegQuality). The output is deterministic for a
given set of parameters.

@param params what to render.
@param model receives the exact model of the distortion: DivisionModel::fromPWithCenter(p, c,
maxRadius(size, c)) with c the distortion centre, and params.k2 as its k2.
@return CV_8UC1, or CV_8UC3 (BGR) when params.color is set, of size params.size.

@throws cv::Exception cv::Error::StsBadSize for a size outside 8x8 to 8000x8000;
cv::Error::StsOutOfRange for p <= -0.5, a negative noiseSigma, a jpegQuality outside [0, 100] or
a model that is not one-to-one on the image; cv::Error::StsBadArg for an unknown kind or a
non-finite p, centre, k2 or noiseSigma.
*/
Mat renderDistortedScene(const SyntheticSceneParams& params, DivisionModel& model);

} // namespace ld
} // namespace cv

#endif
