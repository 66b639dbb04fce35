// ld_correct's two reports of its inputs: the JSON report (--json, cli_report_json.cpp; its keys
// are part of the contract in DESIGN.md) and the summary lines on stderr (cli_report_summary.cpp).
#ifndef LD_SAMPLES_CLI_REPORT_HPP
#define LD_SAMPLES_CLI_REPORT_HPP

#include "cli_input_result.hpp"

#include <string>
#include <vector>

namespace ld_cli {

/** Writes the JSON report of @p results to @p path ("-": stdout): one object, or an array of them
for several inputs. False (and the reason on stderr) when the file cannot be written. */
bool writeJsonReport(const std::string& path, const std::vector<InputResult>& results);

//! The summary line of @p r (its failure, or its model) and its warnings, on stderr.
void printSummary(const InputResult& r);

} // namespace ld_cli

#endif
