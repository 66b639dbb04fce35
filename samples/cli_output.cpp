// JSON, the lines picture and the score plot of ld_correct.
#include "cli_output.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace ld_cli {

using namespace cv;

void JsonWriter::separate()
{
    if (afterKey_)
    {
        afterKey_ = false;
        return;
    }
    if (!first_.empty())
    {
        if (!first_.back())
            out_ += ", ";
        first_.back() = false;
    }
}

JsonWriter& JsonWriter::beginObject() { separate(); out_ += "{"; first_.push_back(true); return *this; }
JsonWriter& JsonWriter::endObject() { out_ += "}"; first_.pop_back(); return *this; }
JsonWriter& JsonWriter::beginArray() { separate(); out_ += "["; first_.push_back(true); return *this; }
JsonWriter& JsonWriter::endArray() { out_ += "]"; first_.pop_back(); return *this; }

JsonWriter& JsonWriter::key(const std::string& k)
{
    value(k);
    out_ += ": ";
    afterKey_ = true;
    return *this;
}

JsonWriter& JsonWriter::value(const std::string& s)
{
    separate();
    out_ += '"';
    for (unsigned char c : s)
    {
        switch (c)
        {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\r': out_ += "\\r"; break;
        case '\t': out_ += "\\t"; break;
        default:
            if (c < 0x20)
            {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out_ += buf;
            }
            else
                out_ += (char)c;
        }
    }
    out_ += '"';
    return *this;
}

JsonWriter& JsonWriter::value(double v)
{
    separate();
    if (!std::isfinite(v))
    {
        out_ += "null";
        return *this;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    out_ += buf;
    return *this;
}

JsonWriter& JsonWriter::value(int v)
{
    separate();
    out_ += std::to_string(v);
    return *this;
}

JsonWriter& JsonWriter::value(bool v)
{
    separate();
    out_ += v ? "true" : "false";
    return *this;
}

namespace {

Mat toBgr8(const Mat& image)
{
    Mat img8;
    if (image.depth() == CV_8U)
        img8 = image;
    else if (image.depth() == CV_16U)
        image.convertTo(img8, CV_8U, 1.0 / 257.0);
    else
    {
        double lo, hi;
        minMaxLoc(image.reshape(1), &lo, &hi);
        image.convertTo(img8, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
    }
    Mat bgr;
    if (img8.channels() == 1)
        cvtColor(img8, bgr, COLOR_GRAY2BGR);
    else if (img8.channels() == 4)
        cvtColor(img8, bgr, COLOR_BGRA2BGR);
    else
        bgr = img8.clone();
    return bgr;
}

//! Well-separated colours: hues stepped by the golden angle.
Scalar lineColour(int i)
{
    const double hue = std::fmod(i * 137.50776, 360.0) / 2.0; // OpenCV hue is 0..180
    Mat hsv(1, 1, CV_8UC3, Scalar(hue, 255, 255)), bgr;
    cvtColor(hsv, bgr, COLOR_HSV2BGR);
    const Vec3b c = bgr.at<Vec3b>(0, 0);
    return Scalar(c[0], c[1], c[2]);
}

} // namespace

Mat drawLines(const Mat& image, const ld::EstimationReport& report)
{
    Mat canvas = toBgr8(image);
    canvas *= 0.6; // dimmed, so the lines stand out
    const int radius = std::max(1, (int)std::lround(std::max(canvas.cols, canvas.rows) / 800.0));
    for (size_t i = 0; i < report.lines.size(); ++i)
    {
        const Scalar colour = lineColour((int)i);
        for (const Point2f& p : report.lines[i].points)
            circle(canvas, Point(cvRound(p.x), cvRound(p.y)), radius, colour, FILLED, LINE_8);
    }
    return canvas;
}

Mat drawScorePlot(const ld::EstimationReport& report)
{
    const int width = 800, height = 500, left = 90, right = 30, top = 50, bottom = 70;
    Mat plot(height, width, CV_8UC3, Scalar(255, 255, 255));
    const std::vector<double>& ps = report.pValues;
    const std::vector<double>& scores = report.houghScores;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double s : scores)
        if (std::isfinite(s))
        {
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
    if (ps.empty() || !std::isfinite(lo))
    {
        putText(plot, "no Hough scores", Point(left, height / 2), FONT_HERSHEY_SIMPLEX, 0.8, Scalar(0, 0, 0), 2, LINE_AA);
        return plot;
    }
    if (hi <= lo)
        hi = lo + 1;
    const double pad = 0.05 * (hi - lo);
    lo = std::max(0.0, lo - pad);
    hi += pad;
    const double pLo = ps.front(), pHi = ps.size() > 1 ? ps.back() : ps.front() + 1;
    auto X = [&](double p) { return left + (p - pLo) / (pHi - pLo) * (width - left - right); };
    auto Y = [&](double s) { return height - bottom - (s - lo) / (hi - lo) * (height - top - bottom); };
    const Scalar black(0, 0, 0), grey(200, 200, 200), blue(180, 90, 20), red(40, 40, 220), green(40, 150, 40);

    // ticks and grid: 5 to 10 steps of a round size on each axis
    auto niceStep = [](double range) {
        const double raw = range / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
        const double n = raw / mag;
        return (n < 1.5 ? 1 : n < 3.5 ? 2 : n < 7.5 ? 5 : 10) * mag;
    };
    const double px = niceStep(pHi - pLo), sy = niceStep(hi - lo);
    for (double p = std::ceil(pLo / px) * px; p <= pHi + 1e-9; p += px)
    {
        const int x = cvRound(X(p));
        line(plot, Point(x, top), Point(x, height - bottom), grey, 1);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", std::abs(p) < 1e-12 ? 0.0 : p);
        putText(plot, buf, Point(x - 12, height - bottom + 22), FONT_HERSHEY_SIMPLEX, 0.5, black, 1, LINE_AA);
    }
    for (double s = std::ceil(lo / sy) * sy; s <= hi + 1e-9; s += sy)
    {
        const int y = cvRound(Y(s));
        line(plot, Point(left, y), Point(width - right, y), grey, 1);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", s);
        putText(plot, buf, Point(34, y + 5), FONT_HERSHEY_SIMPLEX, 0.45, black, 1, LINE_AA);
    }
    rectangle(plot, Point(left, top), Point(width - right, height - bottom), black, 1);

    // The scored values as dots, joined only where both neighbours on the grid were scored: the
    // coarse-to-fine search leaves values out (NaN), and a line across them would invent scores.
    int scored = 0;
    for (size_t i = 0; i < ps.size(); ++i)
    {
        if (!std::isfinite(scores[i]))
            continue;
        ++scored;
        const Point c(cvRound(X(ps[i])), cvRound(Y(scores[i])));
        if (i + 1 < ps.size() && std::isfinite(scores[i + 1]))
            line(plot, c, Point(cvRound(X(ps[i + 1])), cvRound(Y(scores[i + 1]))), blue, 2, LINE_AA);
        circle(plot, c, 3, blue, FILLED, LINE_AA);
    }

    // p0 (the best grid value) and the refined p
    for (size_t i = 0; i < ps.size(); ++i)
        if (std::abs(ps[i] - report.p0) < 1e-9 && std::isfinite(scores[i]))
            circle(plot, Point(cvRound(X(ps[i])), cvRound(Y(scores[i]))), 7, red, 2, LINE_AA);
    // The curve's p is about report.searchRadius: r_max, or a circular fisheye's disc, where the
    // refined model has a p even when the frame's is not defined.
    const double R = report.searchRadius > 0 ? report.searchRadius : report.rMax;
    const double refinedP = 1.0 / (1.0 + report.k1 * R * R) - 1.0;
    if (refinedP >= pLo && refinedP <= pHi)
    {
        const int x = cvRound(X(refinedP));
        for (int y = top; y < height - bottom; y += 10)
            line(plot, Point(x, y), Point(x, std::min(y + 5, height - bottom)), green, 2);
    }
    char title[160];
    if (report.imageCircleRadius > 0)
        std::snprintf(title, sizeof title, "Hough score per p about r = %.0f px (fisheye disc): p0 = %.2f, refined %.4f",
                      R, report.p0, refinedP);
    else
        std::snprintf(title, sizeof title, "Hough score per p (Figure 1): p0 = %.2f, refined p = %.4f", report.p0,
                      refinedP);
    putText(plot, title, Point(left, 24), FONT_HERSHEY_SIMPLEX, 0.6, black, 1, LINE_AA);
    putText(plot, "p (normalised distortion parameter)", Point(width / 2 - 150, height - 20), FONT_HERSHEY_SIMPLEX, 0.6,
            black, 1, LINE_AA);
    // The vertical axis label is drawn horizontally, then turned into the left margin.
    Mat label(26, height - top - bottom, CV_8UC3, Scalar(255, 255, 255));
    putText(label, "summed votes of the N best lines", Point(40, 19), FONT_HERSHEY_SIMPLEX, 0.5, black, 1, LINE_AA);
    Mat rotated;
    rotate(label, rotated, ROTATE_90_COUNTERCLOCKWISE);
    rotated.copyTo(plot(Rect(4, top, rotated.cols, rotated.rows)));
    std::string legend = "o  p0 (best of the grid)   - -  refined p";
    if (scored < (int)ps.size())
        legend += format("   coarse-to-fine search: %d of %d values scored", scored, (int)ps.size());
    putText(plot, legend, Point(left, top - 6), FONT_HERSHEY_SIMPLEX, 0.42, black, 1, LINE_AA);
    return plot;
}

} // namespace ld_cli
