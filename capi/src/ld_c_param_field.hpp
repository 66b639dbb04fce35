// A field of ld_params read or written through its place and type, as ld_param_info describes it
// (offset, LD_PARAM_DOUBLE or an int): how libld_c copies between ld_params and the core's
// EstimationParams row by row, and how the C API's tests read ld_params as a caller would.
// Header-only and private: never installed.
#ifndef LD_C_PARAM_FIELD_HPP
#define LD_C_PARAM_FIELD_HPP

#include "ld/ld.h"

#include <cstddef>
#include <cstring>

namespace ld_c_internal {

//! The field at @p offset of @p p: a double when @p isDouble, else an int (INT, BOOL, ENUM).
inline double paramField(const ld_params& p, size_t offset, bool isDouble)
{
    const char* at = reinterpret_cast<const char*>(&p) + offset;
    if (isDouble)
    {
        double v;
        std::memcpy(&v, at, sizeof v);
        return v;
    }
    int v;
    std::memcpy(&v, at, sizeof v);
    return v;
}

//! Sets that field to @p value (truncated to an int for the int fields).
inline void setParamField(ld_params& p, size_t offset, bool isDouble, double value)
{
    char* at = reinterpret_cast<char*>(&p) + offset;
    if (isDouble)
    {
        std::memcpy(at, &value, sizeof value);
        return;
    }
    const int v = (int)value;
    std::memcpy(at, &v, sizeof v);
}

} // namespace ld_c_internal

#endif
