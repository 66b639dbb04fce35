// Where the real-lens tests find a shared realgt set: $LD_TEST_DATA/realgt/NAME (a relative
// LD_TEST_DATA is tried from the source tree too). Empty when it is not there: the test skips.
#ifndef LD_TEST_REALGT_TEST_DATA_HPP
#define LD_TEST_REALGT_TEST_DATA_HPP

#include <cstdlib>
#include <string>
#include <sys/stat.h>

inline std::string realgtSetFolder(const std::string& name)
{
    const char* dir = std::getenv("LD_TEST_DATA");
    if (!dir || !*dir)
        return "";
    std::string d = std::string(dir) + "/realgt/" + name;
    struct stat st;
    if (stat((d + "/gt.json").c_str(), &st) != 0 && dir[0] != '/')
        d = std::string(LD_SOURCE_DIR) + "/" + d;
    return stat((d + "/gt.json").c_str(), &st) == 0 ? d : "";
}

#endif
