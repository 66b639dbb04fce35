// An OpenCV program that knows nothing of ld: it reads a camera matrix and distortion
// coefficients (the keys of OpenCV's calibration sample) and corrects an image with
// cv::undistort or cv::fisheye::undistortImage.
//   opencv_undistort CAMERA_FILE NODE INPUT OUTPUT [REFERENCE MAX_MEAN_DIFF]   (NODE: rational or fisheye)
// With a REFERENCE image (ld's own correction), it also fails unless the mean absolute difference
// over the pixels both images cover stays below MAX_MEAN_DIFF grey levels.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 5 && argc != 7)
    {
        std::fprintf(stderr, "usage: opencv_undistort CAMERA_FILE NODE INPUT OUTPUT [REFERENCE MAX_MEAN_DIFF]\n");
        return 2;
    }
    cv::FileStorage fs(argv[1], cv::FileStorage::READ);
    const cv::FileNode node = fs[argv[2]];
    cv::Mat K, D;
    std::string model;
    node["camera_matrix"] >> K;
    node["distortion_coefficients"] >> D;
    node["distortion_model"] >> model;
    const cv::Mat image = cv::imread(argv[3], cv::IMREAD_UNCHANGED);
    if (K.empty() || D.empty() || image.empty())
    {
        std::fprintf(stderr, "opencv_undistort: cannot read the camera or the image\n");
        return 1;
    }
    cv::Mat fixed;
    if (model == "fisheye")
        cv::fisheye::undistortImage(image, fixed, K, D, K);
    else
        cv::undistort(image, fixed, K, D);
    std::printf("%s: %s, %d coefficients\n", argv[2], model.c_str(), (int)D.total());
    if (!cv::imwrite(argv[4], fixed))
        return 1;
    if (argc == 7)
    {
        const cv::Mat reference = cv::imread(argv[5], cv::IMREAD_UNCHANGED);
        if (reference.size() != fixed.size() || reference.type() != fixed.type())
        {
            std::fprintf(stderr, "opencv_undistort: the reference is not of the output's size and type\n");
            return 1;
        }
        // Both leave black where no source pixel is; compare where both have one.
        cv::Mat a, b, covered;
        fixed.convertTo(a, CV_32F);
        reference.convertTo(b, CV_32F);
        cv::Mat grayA = a.reshape(1, a.rows * a.cols).clone(), grayB = b.reshape(1, b.rows * b.cols).clone();
        cv::reduce(grayA, grayA, 1, cv::REDUCE_MAX);
        cv::reduce(grayB, grayB, 1, cv::REDUCE_MAX);
        covered = (grayA > 0) & (grayB > 0);
        cv::Mat perPixel;
        cv::reduce(cv::Mat(cv::abs(a - b)).reshape(1, a.rows * a.cols), perPixel, 1, cv::REDUCE_AVG);
        const double diff = cv::mean(perPixel, covered)[0];
        const double coverage = (double)cv::countNonZero(covered) / covered.total();
        std::printf("mean |opencv - ld| = %.3f grey levels over %.1f%% of the pixels\n", diff, 100.0 * coverage);
        if (!(diff <= std::atof(argv[6])) || coverage < 0.5)
            return 1;
    }
    return 0;
}
