// ld_correct --camera-cache: one model per camera (EXIF make, model, focal length) and image
// size, kept in a file across runs.
#ifndef LD_SAMPLES_CLI_CAMERA_CACHE_HPP
#define LD_SAMPLES_CLI_CAMERA_CACHE_HPP

#include "cli_batch_run.hpp"
#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <vector>

namespace ld_cli {

/** --camera-cache: each photo's camera (EXIF make, model, focal length) and size choose its model.
A camera in the cache is applied; a new one (or, with --refresh-cache, one of this run) waits for
its first --cache-photos photos, estimated jointly, whose model then corrects them and the rest.
Photos without a camera in their EXIF are estimated alone and not cached. */
void processCameraCache(const Options& o, bool many, std::vector<InputResult>& results, Progress& progress);

} // namespace ld_cli

#endif
