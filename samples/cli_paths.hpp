// The file-name helpers every part of ld_correct uses: is it a folder, does it exist, a name's stem
// and extension (made outputs are named from the input's).
#ifndef LD_SAMPLES_CLI_PATHS_HPP
#define LD_SAMPLES_CLI_PATHS_HPP

#include <string>

namespace ld_cli {

bool isDirectory(const std::string& path);
bool fileExists(const std::string& path);
//! The file name without its folder and its extension.
std::string stemOf(const std::string& path);
//! The extension with its dot, as written (".png" when the name has none).
std::string extensionOf(const std::string& path);
//! extensionOf in lower case.
std::string lowercaseExtensionOf(const std::string& path);
//! A JPEG file name (.jpg, .jpeg, .jpe in any case).
bool isJpegPath(const std::string& path);

} // namespace ld_cli

#endif
