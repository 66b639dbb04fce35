// File-name helpers of ld_correct (see cli_paths.hpp).
#include "cli_paths.hpp"

#include <cctype>
#include <sys/stat.h>

namespace ld_cli {

bool isDirectory(const std::string& path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool fileExists(const std::string& path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

std::string stemOf(const std::string& path)
{
    const size_t slash = path.find_last_of('/');
    std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const size_t dot = name.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

std::string extensionOf(const std::string& path)
{
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return ".png";
    return path.substr(dot);
}

std::string lowercaseExtensionOf(const std::string& path)
{
    std::string ext = extensionOf(path);
    for (char& ch : ext)
        ch = (char)std::tolower((unsigned char)ch);
    return ext;
}

bool isJpegPath(const std::string& path)
{
    const std::string ext = lowercaseExtensionOf(path);
    return ext == ".jpg" || ext == ".jpeg" || ext == ".jpe";
}

} // namespace ld_cli
