// The joint estimates of ld_correct (see cli_joint_estimate.hpp).
#include "cli_joint_estimate.hpp"
#include "cli_process_image.hpp"

#include <memory>

namespace ld_cli {

using namespace cv;

namespace {

/** Image @p k's report of joint estimate @p joint: its own lines, E and edges, with the joint
estimate's p0 and score curve (the model comes from that curve, so the score plot and the JSON
show it), its refinement, how far to trust it, and the timings of the stages it shared. */
ld::EstimationReport imageReport(const ld::JointEstimationReport& joint, size_t k)
{
    ld::EstimationReport r = joint.images[k];
    const ld::EstimationReport& all = joint.joint;
    // The score curve the model comes from.
    r.p0 = all.p0;
    r.pValues = all.pValues;
    r.houghScores = all.houghScores;
    // Its refinement.
    r.newton = all.newton;
    r.ceres = all.ceres;
    r.refinedBy = all.refinedBy;
    r.fittedModel = all.fittedModel;
    // How far to trust it.
    r.pStd = all.pStd;
    r.cornerStd = all.cornerStd;
    r.imageStd = all.imageStd;
    r.evidence = all.evidence;
    r.reliable = all.reliable;
    r.warnings = all.warnings;
    // Stage 1 ran on this image alone, the stages after it on every image together.
    const double edgesMs = r.timings.edges;
    r.timings = all.timings;
    r.timings.edges = edgesMs;
    return r;
}

} // namespace

void processJoint(const Options& o, std::vector<InputResult>& results, Progress& progress)
{
    const size_t n = o.inputs.size();
    const bool many = n > 1 || o.folderInput;
    std::vector<Mat> images(n);
    progress.stage("reading the inputs");
    forEachInput(o, n, [&](size_t i) {
        if (!results[i].planFailed)
            readInput(o.inputs[i], results[i], images[i]);
    });
    std::vector<size_t> used;
    std::vector<Mat> batch;
    for (size_t i = 0; i < n; ++i)
    {
        if (images[i].empty())
            continue;
        if (!batch.empty() && images[i].size() != batch.front().size())
        {
            results[i].size = images[i].size();
            results[i].failure = { EXIT_INPUT, "size_mismatch",
                                   format("--joint needs images of one size: this one is %dx%d, %s is %dx%d",
                                          images[i].cols, images[i].rows, o.inputs[used.front()].c_str(),
                                          batch.front().cols, batch.front().rows) };
            continue;
        }
        used.push_back(i);
        batch.push_back(images[i]);
    }
    jointEstimate(o, used, batch, images, many, results, progress, nullptr);
}

bool jointEstimate(const Options& o, const std::vector<size_t>& used, const std::vector<Mat>& batch,
                   const std::vector<Mat>& images, bool many, std::vector<InputResult>& results, Progress& progress,
                   ld::DivisionModel* modelOut)
{
    if (batch.empty())
        return false;
    progress.stage(format("estimating one model from %zu images", batch.size()));
    auto report = std::make_shared<ld::JointEstimationReport>();
    ld::DivisionModel model;
    const double t0 = nowMs();
    // The joint estimate failed (or was refused): every image of it fails the same way.
    auto failAll = [&](const InputFailure& f) {
        for (size_t i : used)
        {
            results[i].size = images[i].size();
            results[i].channels = images[i].channels();
            results[i].estimated = true;
            results[i].failure = f;
        }
        return false;
    };
    try
    {
        model = ld::estimateDivisionModelJoint(batch, o.params, report.get());
    }
    catch (const cv::Exception& e)
    {
        return failAll(failureOf(e));
    }
    const double estimateMs = nowMs() - t0;
    if (o.requireReliable && !report->joint.reliable)
        return failAll({ EXIT_UNRELIABLE, "unreliable", unreliableMessage(report->joint) });
    forEachInput(o, used.size(), [&](size_t k) {
        const size_t i = used[k];
        InputResult& r = results[i];
        r.estimated = true;
        r.joint = report;
        r.report = imageReport(*report, k);
        r.estimateMs = estimateMs;
        processReadImage(o, o.inputs[i], images[i], many, r, &model);
        progress.done(o.inputs[i]);
    });
    if (modelOut)
        *modelOut = model;
    return true;
}

} // namespace ld_cli
