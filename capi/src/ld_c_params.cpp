// The parameters of the C API: ld_params' fields, their defaults, their checks and their
// descriptions (ld_params_init, ld_param_count, ld_param_describe), every one a row of the core's
// table of parameters, so that ld.h, libld_c and the core cannot drift apart.
#include "ld/ld.h"
#include "ld_c_internal.hpp"
#include "ld_c_param_field.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

// The core's table of parameters (modules/ld/src, private to this project, not installed; the
// target ld_private_headers): ld_params' fields and their copies to and from
// cv::ld::EstimationParams are generated from it.
#include "params_table.hpp"

#include <cstddef>
#include <cstring>
#include <type_traits>

using namespace ld_c_internal;

namespace {

struct CField
{
    const char* name;
    size_t offset;
    int type; // a cv::ld::ParamType
};
typedef double CTypeDOUBLE;
typedef int CTypeINT;
typedef int CTypeBOOL;
typedef int CTypeENUM;
// A row whose C field ld.h lacks, or declares with another type, does not compile.
#define LD_C_FIELD(stage, type, field, flag, cField, ...)                                                              \
    { #cField, offsetof(ld_params, cField), cv::ld::PARAM_TYPE_##type },
const CField kCFields[] = { LD_PARAMS_TABLE(LD_C_FIELD) };
#undef LD_C_FIELD
#define LD_C_FIELD_TYPE(stage, type, field, flag, cField, ...)                                                         \
    static_assert(std::is_same<decltype(ld_params::cField), CType##type>::value,                                      \
                  "ld_params::" #cField " has the wrong type");
LD_PARAMS_TABLE(LD_C_FIELD_TYPE)
#undef LD_C_FIELD_TYPE
constexpr size_t kParamCount = sizeof kCFields / sizeof kCFields[0];
static_assert((int)LD_PARAM_DOUBLE == (int)cv::ld::PARAM_TYPE_DOUBLE &&
                  (int)LD_PARAM_INT == (int)cv::ld::PARAM_TYPE_INT &&
                  (int)LD_PARAM_BOOL == (int)cv::ld::PARAM_TYPE_BOOL &&
                  (int)LD_PARAM_ENUM == (int)cv::ld::PARAM_TYPE_ENUM,
              "ld_param_type and cv::ld::ParamType");
static_assert((int)LD_STAGE_EDGES == (int)cv::ld::PARAM_STAGE_EDGES &&
                  (int)LD_STAGE_HOUGH == (int)cv::ld::PARAM_STAGE_HOUGH &&
                  (int)LD_STAGE_REFINEMENT == (int)cv::ld::PARAM_STAGE_REFINEMENT,
              "ld_param_stage and cv::ld::ParamStage");

double fieldValue(const ld_params& p, const CField& f)
{
    return ld_c_internal::paramField(p, f.offset, f.type == cv::ld::PARAM_TYPE_DOUBLE);
}

void setField(ld_params& p, const CField& f, double value)
{
    ld_c_internal::setParamField(p, f.offset, f.type == cv::ld::PARAM_TYPE_DOUBLE, value);
}

//! The core's parameters of a caller's (complete) ld_params, validated: a bad one fails naming its field.
cv::ld::EstimationParams toCore(const ld_params& p)
{
    cv::ld::EstimationParams e;
    for (size_t i = 0; i < kParamCount; ++i)
    {
        const double v = fieldValue(p, kCFields[i]);
        if (kCFields[i].type == cv::ld::PARAM_TYPE_BOOL && v != 0 && v != 1)
            fail(LD_ERROR_INVALID_ARGUMENT, "params->%s must be 0 or 1, got %d", kCFields[i].name, (int)v);
        cv::ld::setParam(e, i, v);
    }
    cv::String bad, message;
    int code = 0;
    if (!cv::ld::validateParams(e, &bad, &message, &code))
    {
        const int i = cv::ld::findParam(bad);
        fail(statusOfCvCode(code), "params->%s: %s", i >= 0 ? kCFields[i].name : bad.c_str(), message.c_str());
    }
    return e;
}

ld_params defaultParams()
{
    const cv::ld::EstimationParams e;
    ld_params p;
    std::memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    for (size_t i = 0; i < kParamCount; ++i)
        setField(p, kCFields[i], cv::ld::getParam(e, i));
    return p;
}

} // namespace

namespace ld_c_internal {

cv::ld::EstimationParams estimationParams(const ld_params* params)
{
    ld_params p = defaultParams();
    if (params)
        readStruct(params, "params", p);
    return toCore(p);
}

} // namespace ld_c_internal

extern "C" {

LD_API ld_status ld_params_init(ld_params* params)
{
    return guard("ld_params_init", [&] {
        checkStructSize(params, "params");
        writeStruct(params, defaultParams());
    });
}

LD_API size_t ld_param_count(void) { return kParamCount; }

LD_API ld_status ld_param_describe(size_t index, ld_param_info* info)
{
    return guard("ld_param_describe", [&] {
        prepareOutput(info, "info");
        if (index >= kParamCount)
            fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: ld_params has %zu parameters", index, kParamCount);
        const cv::ld::ParamInfo& c = cv::ld::paramInfo(index);
        if (std::strcmp(c.cName, kCFields[index].name) != 0)
            fail(LD_ERROR_INTERNAL, "the core's parameter %zu is %s, not %s: libopencv_ld is another version", index,
                 c.cName, kCFields[index].name);
        ld_param_info v;
        std::memset(&v, 0, sizeof v);
        v.struct_size = sizeof v;
        v.name = kCFields[index].name;
        v.cli_flag = c.flag;
        v.cxx_name = c.name;
        v.offset = kCFields[index].offset;
        v.type = c.type; // ld_param_type and cv::ld::ParamType have the same values
        v.stage = c.stage;
        v.default_value = c.defaultValue;
        v.min_value = c.minValue;
        v.max_value = c.maxValue;
        v.min_exclusive = c.minExclusive ? 1 : 0;
        v.max_exclusive = c.maxExclusive ? 1 : 0;
        v.choices = c.choices;
        v.help = c.help;
        writeStruct(info, v);
    });
}

} // extern "C"
