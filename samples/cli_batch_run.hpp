// How ld_correct runs a batch: several inputs at once (--jobs), with a "[k/N] name" progress line
// on a terminal.
#ifndef LD_SAMPLES_CLI_BATCH_RUN_HPP
#define LD_SAMPLES_CLI_BATCH_RUN_HPP

#include "cli_correct_options.hpp"

#include <opencv2/core.hpp>

#include <atomic>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <unistd.h>

namespace ld_cli {

/** "[k/N] name" on stderr, rewritten in place, while many inputs are processed, when stderr is a
terminal (a log file or a pipe gets only the summary lines). Safe to call from worker threads. */
class Progress
{
public:
    Progress(const Options& o, size_t total)
        : enabled_(!o.quiet && total > 1 && isatty(fileno(stderr))), total_(total)
    {
    }
    ~Progress() { clear(); }
    void stage(const std::string& what)
    {
        if (!enabled_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        show(what);
    }
    void done(const std::string& name)
    {
        if (!enabled_)
            return;
        const size_t k = ++done_;
        std::lock_guard<std::mutex> lock(mutex_);
        show(cv::format("[%zu/%zu] %s", k, total_, name.c_str()));
    }
    void clear()
    {
        if (!enabled_ || !shown_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        std::fputs("\r\033[K", stderr);
        std::fflush(stderr);
        shown_ = false;
    }

private:
    void show(const std::string& text)
    {
        // One terminal line: a long path would wrap, and \r would then rewrite only its tail.
        std::string line = "ld_correct: " + text;
        if (line.size() > 79)
            line = line.substr(0, 76) + "...";
        std::fprintf(stderr, "\r\033[K%s", line.c_str());
        std::fflush(stderr);
        shown_ = true;
    }
    const bool enabled_;
    const size_t total_;
    std::atomic<size_t> done_{ 0 };
    std::mutex mutex_;
    bool shown_ = false;
};

/** Runs body(i) for every input, several at once unless --jobs 1. Each image's own estimate is
then sequential (OpenCV runs a nested parallel_for_ serially), which for many images is faster
than one image at a time with every core on it: the Hough stage does not scale to all cores. */
void forEachInput(const Options& o, size_t n, const std::function<void(size_t)>& body);

} // namespace ld_cli

#endif
