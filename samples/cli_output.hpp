// What ld_correct writes besides the corrected image: JSON, the lines picture, the score plot.
#ifndef LD_SAMPLES_CLI_OUTPUT_HPP
#define LD_SAMPLES_CLI_OUTPUT_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <string>
#include <vector>

namespace ld_cli {

/** A minimal streaming JSON writer: numbers as JSON numbers (non-finite ones as null, which JSON
lacks), strings escaped, commas placed by the writer. */
class JsonWriter
{
public:
    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(const std::string& k);
    JsonWriter& value(const std::string& s);
    JsonWriter& value(const char* s) { return value(std::string(s)); }
    JsonWriter& value(double v);
    JsonWriter& value(int v);
    JsonWriter& value(bool v);
    std::string str() const { return out_; }

private:
    void separate();
    std::string out_;
    std::vector<bool> first_; // per open container: nothing written in it yet
    bool afterKey_ = false;
};

//! The image (as 8-bit BGR, dimmed) with the points of each detected line in its own colour.
cv::Mat drawLines(const cv::Mat& image, const cv::ld::EstimationReport& report);

//! The Hough score for every p (the paper's Figure 1) with axes, ticks, labels, p0 and p marked.
cv::Mat drawScorePlot(const cv::ld::EstimationReport& report);

} // namespace ld_cli

#endif
