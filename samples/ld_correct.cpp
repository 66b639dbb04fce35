// ld_correct: corrects the radial lens distortion of photographs, from the photographs alone.
//
// The command-line contract (options, JSON keys, exit codes) is fixed by DESIGN.md; run
// `ld_correct --help` for it. This file is main(): it runs the steps that the cli_*.cpp
// files hold (README, Layout). The method is cv::ld::estimateDivisionModel and
// cv::ld::undistortDivision.
#include "cli_batch_plan.hpp"
#include "cli_batch_run.hpp"
#include "cli_camera_cache.hpp"
#include "cli_correct_options.hpp"
#include "cli_demo.hpp"
#include "cli_input_result.hpp"
#include "cli_joint_estimate.hpp"
#include "cli_model_export.hpp"
#include "cli_process_image.hpp"
#include "cli_report.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

using namespace cv;
using namespace ld_cli;

int main(int argc, char** argv)
{
    Options o = parseCommandLine(argc, argv);
    std::vector<InputResult> results;
    ld::DivisionModel fixed;
    const ld::DivisionModel* fixedModel = nullptr;
    if (!o.applyModel.empty())
    {
        fixed = readModel(o.applyModel, &o.applyModelSize);
        fixedModel = &fixed;
    }

    if (o.demo)
        results.push_back(runDemo(o, fixedModel));
    else
    {
        const bool many = o.inputs.size() > 1 || o.folderInput;
        results.resize(o.inputs.size());
        planOutputs(o, many, results);
        Progress progress(o, o.inputs.size());
        if (!o.cameraCache.empty())
        {
            try
            {
                processCameraCache(o, many, results, progress);
            }
            catch (const std::exception& e)
            {
                std::fprintf(stderr, "ld_correct: %s\n", e.what());
                return EXIT_INPUT;
            }
        }
        else if (o.joint)
            processJoint(o, results, progress);
        else
            forEachInput(o, o.inputs.size(), [&](size_t i) {
                processInput(o, o.inputs[i], many, results[i], fixedModel);
                progress.done(o.inputs[i]);
            });
        progress.clear();
    }

    int exitCode = EXIT_OK;
    for (const InputResult& r : results)
    {
        if (!r.ok)
            exitCode = std::max(exitCode, r.failure.code);
        if (!o.quiet || !r.ok)
            printSummary(r);
    }

    exitCode = std::max(exitCode, writeModelFiles(o, results));
    if (!o.json.empty() && !writeJsonReport(o.json, results))
        exitCode = std::max(exitCode, (int)EXIT_INPUT);
    return exitCode;
}
