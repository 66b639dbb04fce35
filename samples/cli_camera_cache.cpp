// The camera cache of ld_correct: its file (read, merged with other runs' entries and replaced
// atomically) and the run that applies it (see cli_camera_cache.hpp).
#include "cli_camera_cache.hpp"
#include "cli_joint_estimate.hpp"
#include "cli_options.hpp"
#include "cli_paths.hpp"
#include "cli_process_image.hpp"

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ld_cli {

using namespace cv;
using cli::usageError;

namespace {

//! A camera of the cache: its model, for photos of this camera at this size.
struct CachedCamera
{
    std::string make, model;
    double focalLength = 0;
    Size size;
    ld::DivisionModel division;
    int photos = 0;
};

std::map<std::string, CachedCamera> loadCameraCache(const std::string& path)
{
    std::map<std::string, CachedCamera> cache;
    if (!fileExists(path))
        return cache;
    try
    {
        FileStorage fs(path, FileStorage::READ);
        if (!fs.isOpened())
            usageError("cannot read the camera cache '" + path + "'");
        for (const FileNode& n : fs["cameras"])
        {
            CachedCamera c;
            c.make = (std::string)n["make"];
            c.model = (std::string)n["model"];
            c.focalLength = (double)n["focal_length"];
            c.size = Size((int)n["image_width"], (int)n["image_height"]);
            c.photos = (int)n["photos"];
            n["division_model"] >> c.division;
            cache[(std::string)n["key"]] = c;
        }
    }
    catch (const cv::Exception& e)
    {
        usageError("the camera cache '" + path + "' is malformed: " + e.err);
    }
    return cache;
}

/** Writes the cache: entries of other runs read again just before (another process may have
added cameras since), this run's entries over them; written beside and renamed over the file, so
a reader never sees half a file. */
void saveCameraCache(const std::string& path, const std::map<std::string, CachedCamera>& mine,
                     const std::set<std::string>& estimatedHere)
{
    std::map<std::string, CachedCamera> all = loadCameraCache(path);
    for (const auto& [key, c] : mine)
        if (estimatedHere.count(key) || !all.count(key))
            all[key] = c;
    const std::filesystem::path target(path);
    const std::string tmp = (target.parent_path() / ("." + target.stem().string() + format(".%d", (int)getpid()) +
                                                     target.extension().string()))
                                .string();
    {
        FileStorage fs(tmp, FileStorage::WRITE);
        if (!fs.isOpened())
            throw std::runtime_error("cannot write the camera cache '" + path + "'");
        fs << "cameras" << "[";
        for (const auto& [key, c] : all)
        {
            fs << "{" << "key" << key << "make" << c.make << "model" << c.model << "focal_length" << c.focalLength
               << "image_width" << c.size.width << "image_height" << c.size.height << "photos" << c.photos;
            fs << "p" << c.division.pForImage(c.size);
            fs << "division_model" << c.division << "}";
        }
        fs << "]";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec)
        throw std::runtime_error("cannot write the camera cache '" + path + "': " + ec.message());
}

} // namespace

void processCameraCache(const Options& o, bool many, std::vector<InputResult>& results, Progress& progress)
{
    std::map<std::string, CachedCamera> cache = loadCameraCache(o.cameraCache);
    std::set<std::string> estimatedHere;
    const size_t n = o.inputs.size();
    std::vector<Mat> images(n);
    std::map<std::string, std::vector<size_t>> pending;
    auto flush = [&](const std::string& key) {
        const std::vector<size_t> used = pending[key];
        pending.erase(key);
        std::vector<Mat> batch;
        for (size_t i : used)
            batch.push_back(images[i]);
        ld::DivisionModel model;
        if (jointEstimate(o, used, batch, images, many, results, progress, &model))
        {
            const InputResult& first = results[used.front()];
            CachedCamera c;
            c.make = first.exif.make;
            c.model = first.exif.model;
            c.focalLength = first.exif.focalLength;
            c.size = images[used.front()].size();
            c.division = model;
            c.photos = (int)used.size();
            cache[key] = c;
            estimatedHere.insert(key);
        }
        for (size_t i : used)
        {
            results[i].cacheStatus = "estimated";
            results[i].cachePhotos = (int)used.size();
            images[i].release();
        }
    };
    for (size_t i = 0; i < n; ++i)
    {
        InputResult& r = results[i];
        if (r.planFailed || !readInput(o.inputs[i], r, images[i]))
            continue;
        if (r.exif.make.empty() && r.exif.model.empty())
        {
            r.cacheStatus = "no_camera";
            processReadImage(o, o.inputs[i], images[i], many, r, nullptr);
            images[i].release();
            progress.done(o.inputs[i]);
            continue;
        }
        const std::string key = format("%s|%s|%gmm|%dx%d", r.exif.make.c_str(), r.exif.model.c_str(),
                                       r.exif.focalLength, images[i].cols, images[i].rows);
        r.cacheKey = key;
        auto hit = cache.find(key);
        if (hit != cache.end() && (!o.refreshCache || estimatedHere.count(key)))
        {
            r.cacheStatus = "hit";
            r.cachePhotos = hit->second.photos;
            processReadImage(o, o.inputs[i], images[i], many, r, &hit->second.division);
            images[i].release();
            progress.done(o.inputs[i]);
            continue;
        }
        pending[key].push_back(i);
        if ((int)pending[key].size() >= o.cachePhotos)
            flush(key);
    }
    while (!pending.empty())
        flush(pending.begin()->first);
    if (!estimatedHere.empty())
        saveCameraCache(o.cameraCache, cache, estimatedHere);
}

} // namespace ld_cli
