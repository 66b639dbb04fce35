// A rendered test scene as a test case: the kind, size, distortion, noise and JPEG quality of a
// synthetic scene (synthetic_scene.hpp), printable in a test's message.
#ifndef LD_TEST_SCENE_CASE_HPP
#define LD_TEST_SCENE_CASE_HPP

#include "synthetic_scene.hpp"

#include <ostream>

namespace ld_test {

struct SceneCase
{
    int kind;
    cv::Size size;
    double p;
    double noise;
    int jpeg;
    bool color = false;
};

inline std::ostream& operator<<(std::ostream& os, const SceneCase& c)
{
    return os << "kind " << c.kind << " " << c.size << " p=" << c.p << " noise=" << c.noise << " jpeg=" << c.jpeg;
}

//! The scene of @p c (its layout and noise from @p seed); its true model in @p truth.
inline cv::Mat renderScene(const SceneCase& c, int seed, cv::ld::DivisionModel& truth)
{
    cv::ld::SyntheticSceneParams sp(c.kind, c.size, c.p, c.noise, seed);
    sp.jpegQuality = c.jpeg;
    sp.color = c.color;
    return cv::ld::renderDistortedScene(sp, truth);
}

inline cv::Mat renderScene(const SceneCase& c, int seed)
{
    cv::ld::DivisionModel truth;
    return renderScene(c, seed, truth);
}

} // namespace ld_test

#endif
