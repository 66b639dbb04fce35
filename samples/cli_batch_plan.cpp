// The names and the protection of ld_correct's outputs (see cli_batch_plan.hpp).
#include "cli_batch_plan.hpp"
#include "cli_image_writer.hpp"
#include "cli_paths.hpp"

#include <filesystem>
#include <map>

namespace ld_cli {

std::string outputPath(const std::string& path, const std::string& input, const std::string& relDir,
                       const std::string& suffix, bool many, const std::string& ext)
{
    if (path.empty())
        return std::string();
    // One input and an existing folder: the output goes into it, named as for several inputs.
    if (!many && !isDirectory(path) && path.back() != '/')
        return path;
    std::string folder = path;
    while (folder.size() > 1 && folder.back() == '/')
        folder.pop_back();
    if (!relDir.empty())
        folder += "/" + relDir;
    return folder + "/" + stemOf(input) + suffix + ext;
}

namespace {

//! The corrected image of input @p input: -o (a file or a folder), or beside the input with --suffix.
std::string mainOutputPath(const Options& o, const std::string& input, const std::string& relDir, bool many)
{
    const std::string ext = o.format.empty() ? extensionOf(input) : "." + o.format;
    if (o.output.empty())
    {
        if (!o.suffixGiven)
            return std::string();
        const std::filesystem::path parent = std::filesystem::path(input).parent_path();
        return (parent.empty() ? std::string() : parent.string() + "/") + stemOf(input) + o.suffix + ext;
    }
    return outputPath(o.output, input, relDir, o.suffix, many, ext);
}

} // namespace

void planOutputs(const Options& o, bool many, std::vector<InputResult>& results)
{
    setOverwrite(o.overwrite);
    setWriteQuality(o.quality);
    for (const std::string& input : o.inputs)
        protectInput(input);
    std::map<std::string, size_t> claimed; // normalised output path -> the input that writes it
    for (size_t i = 0; i < o.inputs.size(); ++i)
    {
        InputResult& r = results[i];
        r.image = o.inputs[i];
        r.relDir = i < o.relDirs.size() ? o.relDirs[i] : std::string();
        r.output = mainOutputPath(o, o.inputs[i], r.relDir, many);
        if (r.output.empty())
            continue;
        std::error_code ec;
        std::string key = std::filesystem::weakly_canonical(r.output, ec).string();
        if (ec)
            key = std::filesystem::absolute(r.output).lexically_normal().string();
        auto earlier = claimed.find(key);
        try
        {
            if (earlier != claimed.end())
                throw OutputRefused("output_collision", "the output '" + r.output + "' is also the output of '" +
                                                            o.inputs[earlier->second] +
                                                            "' (use --recursive to keep the folders apart, or --suffix)");
            claimed[key] = i;
            guardOutput(r.output);
        }
        catch (const OutputRefused& e)
        {
            r.failure = { EXIT_PROTECTED, e.status, e.what() };
            r.planFailed = true;
        }
    }
}

} // namespace ld_cli
