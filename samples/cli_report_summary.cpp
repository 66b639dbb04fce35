// ld_correct's summary on stderr: one line per input and its warnings (see cli_report.hpp).
#include "cli_report.hpp"
#include "cli_model_text.hpp"

#include <cmath>
#include <cstdio>

namespace ld_cli {

using namespace cv;

namespace {

//! "p = ... +- ..." or, for a lens with no p (its singular circle inside the frame), its kappa.
std::string lensFigure(const ld::EstimationReport& rep)
{
    if (std::isfinite(rep.p))
        return cv::format("p = %.4f +- %.4f", rep.p, rep.pStd);
    return cv::format("kappa = %.4f +- %.4f (no p: the singular circle lies inside the frame)", rep.kappa, rep.kappaStd);
}

//! "1 line", "28 lines"
std::string counted(int n, const char* noun)
{
    return cv::format("%d %s%s", n, noun, n == 1 ? "" : "s");
}

} // namespace

void printSummary(const InputResult& r)
{
    if (!r.ok)
    {
        std::fprintf(stderr, "ld_correct: %s: %s\n", r.image.c_str(), r.failure.message.c_str());
        return;
    }
    const std::string found = counted(r.report.numLines, "line") + ", " + counted(r.report.numPoints, "point");
    if (r.joint)
        std::fprintf(stderr, "%s: joint %s (p0 = %.2f) from %zu images, %s; this image: %s, E = %.4g px^2\n",
                     r.image.c_str(), lensFigure(r.joint->joint).c_str(), r.report.p0, r.joint->images.size(),
                     modelFigure(r.model, r.joint->joint.fittedModel).c_str(), found.c_str(), r.report.error);
    else if (r.estimated)
        std::fprintf(stderr, "%s: %s (p0 = %.2f), %s, %s, E = %.4g px^2 (E(p0) = %.4g), %.0f ms, %s\n",
                     r.image.c_str(), lensFigure(r.report).c_str(), r.report.p0,
                     modelFigure(r.model, r.report.fittedModel).c_str(), found.c_str(), r.report.error,
                     r.report.error0, r.estimateMs, r.report.reliable ? "reliable" : "UNRELIABLE (see the warnings)");
    else if (r.rescaledFrom.area() > 0)
        std::fprintf(stderr, "%s: corrected with the saved model (p = %.4f), rescaled from %dx%d to %dx%d\n",
                     r.image.c_str(), r.model.pForImage(r.size), r.rescaledFrom.width, r.rescaledFrom.height,
                     r.size.width, r.size.height);
    else
        std::fprintf(stderr, "%s: corrected with the saved model (p = %.4f)\n", r.image.c_str(), r.model.pForImage(r.size));
    for (const String& w : r.report.warnings)
        std::fprintf(stderr, "%s: warning: %s\n", r.image.c_str(), w.c_str());
}

} // namespace ld_cli
