// The C API's joint estimates, model files and OpenCV camera models (the last section of ld.h).
// Every entry point runs inside the boundary's guard (ld_c_internal.hpp), so the rules of the rest
// of the API hold here too: no exception crosses, outputs cleared on failure, the message names
// the argument at fault.
#include "ld_c_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>
#include <opencv2/ld/joint_estimation.hpp>
#include <opencv2/ld/opencv_export.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace lci = ld_c_internal;

struct ld_joint_result
{
    ld_result* joint = nullptr;
    std::vector<ld_result*> images;
    std::vector<int> lineImage;

    ld_joint_result() = default;
    ld_joint_result(const ld_joint_result&) = delete;
    ld_joint_result& operator=(const ld_joint_result&) = delete;
    ~ld_joint_result()
    {
        ld_result_destroy(joint);
        for (ld_result* r : images)
            ld_result_destroy(r);
    }
};

namespace {

bool endsWith(const std::string& s, const char* suffix)
{
    const size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

std::string lower(std::string s)
{
    for (char& c : s)
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
    return s;
}

// cv::FileStorage chooses the format from the name and writes XML for any name it does not know:
// only the names it knows are accepted, so that "model.yml.txt" is not silently XML.
void checkStorageName(const char* path)
{
    lci::requireNonNull(path, "path");
    std::string name = lower(path);
    if (endsWith(name, ".gz"))
        name.resize(name.size() - 3);
    if (!endsWith(name, ".yml") && !endsWith(name, ".yaml") && !endsWith(name, ".json") && !endsWith(name, ".xml"))
        lci::fail(LD_ERROR_INVALID_ARGUMENT,
                  "path '%s' must end in .yml, .yaml, .json or .xml (optionally followed by .gz): the extension "
                  "chooses the format", path);
}

// Opening through stdio first gives the system's reason (and keeps OpenCV from logging its own).
void checkOpens(const char* path, const char* mode, const char* what)
{
    std::FILE* f = std::fopen(path, mode);
    if (!f)
        lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot open '%s' for %s: %s", path, what, std::strerror(errno));
    std::fclose(f);
}

cv::FileStorage openForWriting(const char* path)
{
    checkStorageName(path);
    checkOpens(path, "wb", "writing");
    cv::FileStorage fs;
    try
    {
        fs.open(path, cv::FileStorage::WRITE);
    }
    catch (const cv::Exception& e)
    {
        lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot write '%s': %s", path, e.err.c_str());
    }
    if (!fs.isOpened())
        lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot open '%s' for writing", path);
    return fs;
}

void finish(cv::FileStorage& fs, const char* path)
{
    try
    {
        fs.release();
    }
    catch (const cv::Exception& e)
    {
        lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot write '%s': %s", path, e.err.c_str());
    }
}

void checkSize(int width, int height)
{
    if (width == 0 && height == 0)
        return;
    lci::checkImageDims(width, height, "width", "height");
}

void writeCamera(ld_opencv_camera* out, const cv::ld::OpenCVCameraExport& e)
{
    ld_opencv_camera v;
    std::memset(&v, 0, sizeof v);
    v.struct_size = sizeof v;
    v.model = e.model;
    v.image_width = e.imageSize.width;
    v.image_height = e.imageSize.height;
    for (int i = 0; i < 9; ++i)
        v.camera_matrix[i] = e.cameraMatrix.val[i];
    cv::Mat d;
    e.distCoeffs.convertTo(d, CV_64F);
    d = d.reshape(1, 1);
    v.num_coeffs = (int)std::min<size_t>(d.total(), 8);
    for (int i = 0; i < v.num_coeffs; ++i)
        v.dist_coeffs[i] = d.at<double>(0, i);
    v.fit_radius = e.fitRadius;
    v.max_error = e.maxError;
    v.rms_error = e.rmsError;
    v.max_point_error = e.maxPointError;
    v.undistort_points_iterations = e.undistortPointsIterations;
    *out = v;
}

} // namespace

extern "C" {

LD_API ld_status ld_estimate_joint(const ld_image* const* images, size_t count, const ld_params* params,
                                   ld_model* model, ld_report* report, ld_joint_result** result)
{
    if (result)
        *result = nullptr;
    return lci::guard("ld_estimate_joint", [&] {
        if (model)
            lci::prepareOutput(model, "model");
        if (report)
            lci::prepareOutput(report, "report");
        lci::requireNonNull(images, "images");
        if (count == 0)
            lci::fail(LD_ERROR_BAD_SIZE, "count must be >= 1 (the number of images), got 0");
        if (count > (size_t)std::numeric_limits<int>::max())
            lci::fail(LD_ERROR_OUT_OF_RANGE, "count (%zu) is larger than any list of images", count);
        std::vector<cv::Mat> mats;
        mats.reserve(count);
        char name[64];
        for (size_t i = 0; i < count; ++i)
        {
            std::snprintf(name, sizeof name, "images[%zu]", i);
            mats.push_back(lci::estimationImage(images[i], name));
            if (mats[i].size() != mats[0].size())
                lci::fail(LD_ERROR_BAD_SIZE, "images[%zu] is %d x %d but images[0] is %d x %d: a joint estimate "
                                             "takes images of one size (one camera)", i, mats[i].cols, mats[i].rows,
                          mats[0].cols, mats[0].rows);
        }
        const cv::ld::EstimationParams ep = lci::estimationParams(params);
        cv::ld::JointEstimationReport jr;
        cv::ld::DivisionModel m;
        try
        {
            m = cv::ld::estimateDivisionModelJoint(mats, ep, &jr);
        }
        catch (const cv::Exception& e)
        {
            if (e.code == cv::Error::StsObjectNotFound && report)
                lci::storeReport(report, jr.joint, nullptr);
            throw;
        }
        lci::handOver(result, [&](ld_joint_result& r) {
            r.joint = lci::newResult(jr.joint, m);
            r.images.reserve(jr.images.size());
            for (const cv::ld::EstimationReport& img : jr.images)
                r.images.push_back(lci::newResult(img, m));
            r.lineImage = jr.lineImage;
            if (model)
                lci::storeModel(model, m, jr.joint.p);
            if (report)
                lci::storeReport(report, jr.joint, &m);
        });
    });
}

LD_API void ld_joint_result_destroy(ld_joint_result* result) { delete result; }

LD_API ld_status ld_joint_result_joint(const ld_joint_result* result, const ld_result** joint)
{
    return lci::guard("ld_joint_result_joint", [&] {
        lci::requireNonNull(joint, "joint");
        *joint = nullptr;
        lci::requireNonNull(result, "result");
        *joint = result->joint;
    });
}

LD_API ld_status ld_joint_result_image_count(const ld_joint_result* result, size_t* count)
{
    return lci::guard("ld_joint_result_image_count", [&] {
        lci::requireNonNull(count, "count");
        *count = 0;
        lci::requireNonNull(result, "result");
        *count = result->images.size();
    });
}

LD_API ld_status ld_joint_result_image(const ld_joint_result* result, size_t index, const ld_result** image)
{
    return lci::guard("ld_joint_result_image", [&] {
        lci::requireNonNull(image, "image");
        *image = nullptr;
        lci::requireNonNull(result, "result");
        if (index >= result->images.size())
            lci::fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: the estimate has %zu images", index,
                      result->images.size());
        *image = result->images[index];
    });
}

LD_API ld_status ld_joint_result_line_image(const ld_joint_result* result, size_t line_index, size_t* image)
{
    return lci::guard("ld_joint_result_line_image", [&] {
        lci::requireNonNull(image, "image");
        *image = 0;
        lci::requireNonNull(result, "result");
        if (line_index >= result->lineImage.size())
            lci::fail(LD_ERROR_OUT_OF_RANGE, "line_index %zu is out of range: the joint result has %zu lines",
                      line_index, result->lineImage.size());
        *image = (size_t)result->lineImage[line_index];
    });
}

LD_API ld_status ld_model_save(const ld_model* model, int width, int height, const char* path)
{
    return lci::guard("ld_model_save", [&] {
        const cv::ld::DivisionModel m = lci::readModel(model, "model");
        checkSize(width, height);
        cv::FileStorage fs = openForWriting(path);
        fs << "model" << m;
        if (width > 0)
        {
            const cv::Size size(width, height);
            fs << "image_width" << width << "image_height" << height;
            fs << "p" << m.pForImage(size);
        }
        finish(fs, path);
    });
}

LD_API ld_status ld_model_load(const char* path, ld_model* model, int* width, int* height)
{
    if (width)
        *width = 0;
    if (height)
        *height = 0;
    return lci::guard("ld_model_load", [&] {
        lci::prepareOutput(model, "model");
        lci::requireNonNull(path, "path");
        checkOpens(path, "rb", "reading");
        cv::FileStorage fs;
        try
        {
            fs.open(path, cv::FileStorage::READ);
        }
        catch (const cv::Exception& e)
        {
            lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot read '%s': %s", path, e.err.c_str());
        }
        if (!fs.isOpened())
            lci::fail(LD_ERROR_INVALID_ARGUMENT, "cannot open '%s' (no such file, or not YAML, JSON or XML)", path);
        cv::ld::DivisionModel m;
        int w = 0, h = 0;
        try
        {
            const cv::FileNode node = fs["model"];
            if (node.empty())
                lci::fail(LD_ERROR_INVALID_ARGUMENT, "'%s' has no \"model\" entry (write one with ld_model_save)",
                          path);
            node >> m;
            if (!fs["image_width"].empty() && !fs["image_height"].empty())
            {
                fs["image_width"] >> w;
                fs["image_height"] >> h;
            }
        }
        catch (const cv::Exception& e)
        {
            lci::fail(LD_ERROR_INVALID_ARGUMENT, "'%s' holds a malformed model: %s", path, e.err.c_str());
        }
        if (!std::isfinite(m.k1) || !std::isfinite(m.k2) || !std::isfinite(m.center.x) || !std::isfinite(m.center.y))
            lci::fail(LD_ERROR_INVALID_ARGUMENT, "'%s' holds a model with a value that is not finite", path);
        double p = std::numeric_limits<double>::quiet_NaN();
        if (w > 0 && h > 0)
            p = m.pForImage(cv::Size(w, h));
        else
            w = h = 0;
        lci::storeModel(model, m, p);
        if (width)
            *width = w;
        if (height)
            *height = h;
    });
}

LD_API ld_status ld_export_opencv(const ld_model* model, int width, int height, int kind, ld_opencv_camera* camera)
{
    return lci::guard("ld_export_opencv", [&] {
        lci::checkStructSize(camera, "camera"); // still at its first layout
        {
            ld_opencv_camera zero;
            std::memset(&zero, 0, sizeof zero);
            zero.struct_size = sizeof zero;
            *camera = zero;
        }
        const cv::ld::DivisionModel m = lci::readModel(model, "model");
        lci::checkImageDims(width, height, "width", "height");
        if (kind != LD_OPENCV_RATIONAL && kind != LD_OPENCV_FISHEYE)
            lci::fail(LD_ERROR_OUT_OF_RANGE, "kind must be LD_OPENCV_RATIONAL (0) or LD_OPENCV_FISHEYE (1), got %d",
                      kind);
        const cv::Size size(width, height);
        writeCamera(camera, kind == LD_OPENCV_RATIONAL ? cv::ld::exportRationalModel(m, size)
                                                       : cv::ld::exportFisheyeModel(m, size));
    });
}

LD_API ld_status ld_export_opencv_save(const ld_model* model, int width, int height, const char* path)
{
    return lci::guard("ld_export_opencv_save", [&] {
        const cv::ld::DivisionModel m = lci::readModel(model, "model");
        lci::checkImageDims(width, height, "width", "height");
        checkStorageName(path);
        const cv::Size size(width, height);
        // Both fits first: a failing fit leaves no file behind.
        const cv::ld::OpenCVCameraExport rational = cv::ld::exportRationalModel(m, size);
        const cv::ld::OpenCVCameraExport fisheye = cv::ld::exportFisheyeModel(m, size);
        cv::FileStorage fs = openForWriting(path);
        cv::ld::write(fs, "rational", rational);
        cv::ld::write(fs, "fisheye", fisheye);
        finish(fs, path);
    });
}

} // extern "C"
