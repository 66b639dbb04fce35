// Where ld_correct's outputs go, decided before anything is read or written: the names made from
// the inputs (-o file or folder, --suffix, --format, --recursive's subfolders), and the outputs
// refused because they would replace an input, another input's output or (without --overwrite)
// an existing file.
#ifndef LD_SAMPLES_CLI_BATCH_PLAN_HPP
#define LD_SAMPLES_CLI_BATCH_PLAN_HPP

#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <string>
#include <vector>

namespace ld_cli {

/** Where an output of kind @p suffix goes for input @p input: the path itself for one input, a
file in the folder @p path for several inputs, for a folder or a path ending with '/' (in its
subfolder @p relDir; writeImage creates the folders). */
std::string outputPath(const std::string& path, const std::string& input, const std::string& relDir,
                       const std::string& suffix, bool many, const std::string& ext);

/** Where every input's corrected image goes, checked before anything is read or written: an
output that is an input, that another input also writes, or that exists (without --overwrite) is
refused for that input (exit code 5) and the input is not processed. */
void planOutputs(const Options& o, bool many, std::vector<InputResult>& results);

} // namespace ld_cli

#endif
