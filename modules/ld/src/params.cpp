// The estimation parameters, generated from their table (params_table.hpp): the defaults (the
// paper's Tables 2 and 3), the descriptors of paramInfo(), validation and cv::FileStorage support.
#include "precomp.hpp"
#include "params_table.hpp"

#include <climits>
#include <cstddef>
#include <cstring>

namespace cv {
namespace ld {

EstimationParams::EstimationParams()
{
#define LD_PARAM_INIT(stage, type, field, flag, cField, def, lo, hi, bounds, choices, help) field = def;
    LD_PARAMS_TABLE(LD_PARAM_INIT)
#undef LD_PARAM_INIT
}

namespace {

// The table and EstimationParams must list the same fields in the same order: a mirror struct
// built from the table has EstimationParams' layout, field for field.
typedef double LdParamTypeDOUBLE;
typedef int LdParamTypeINT;
typedef bool LdParamTypeBOOL;
typedef int LdParamTypeENUM;
struct TableLayout
{
#define LD_PARAM_MEMBER(stage, type, field, ...) LdParamType##type field;
    LD_PARAMS_TABLE(LD_PARAM_MEMBER)
#undef LD_PARAM_MEMBER
};
#define LD_PARAM_SAME_PLACE(stage, type, field, ...)                                                                \
    static_assert(offsetof(TableLayout, field) == offsetof(EstimationParams, field) &&                               \
                      sizeof(TableLayout::field) == sizeof(EstimationParams::field),                                 \
                  "params_table.hpp and EstimationParams disagree about " #field);
LD_PARAMS_TABLE(LD_PARAM_SAME_PLACE)
#undef LD_PARAM_SAME_PLACE
static_assert(sizeof(TableLayout) == sizeof(EstimationParams),
              "EstimationParams has a field that params_table.hpp does not list");

enum ParamId
{
#define LD_PARAM_ID(stage, type, field, ...) ID_##field,
    LD_PARAMS_TABLE(LD_PARAM_ID)
#undef LD_PARAM_ID
    PARAM_COUNT
};

constexpr bool kMinOpen_CLOSED = false, kMinOpen_OPEN_LO = true, kMinOpen_OPEN_HI = false;
constexpr bool kMaxOpen_CLOSED = false, kMaxOpen_OPEN_LO = false, kMaxOpen_OPEN_HI = true;

const ParamInfo kParams[] = {
#define LD_PARAM_INFO(stage, type, field, flag, cField, def, lo, hi, bounds, choices, help)                          \
    { #field, flag, #cField, PARAM_STAGE_##stage, PARAM_TYPE_##type, (double)(def), (double)(lo), (double)(hi),       \
      kMinOpen_##bounds, kMaxOpen_##bounds, choices, help },
    LD_PARAMS_TABLE(LD_PARAM_INFO)
#undef LD_PARAM_INFO
};
static_assert(sizeof kParams / sizeof kParams[0] == PARAM_COUNT, "one descriptor per parameter");

//! Where each parameter lives in EstimationParams.
const size_t kOffsets[] = {
#define LD_PARAM_OFFSET(stage, type, field, ...) offsetof(EstimationParams, field),
    LD_PARAMS_TABLE(LD_PARAM_OFFSET)
#undef LD_PARAM_OFFSET
};

template <class T>
T& member(EstimationParams& p, size_t index)
{
    return *reinterpret_cast<T*>(reinterpret_cast<char*>(&p) + kOffsets[index]);
}

template <class T>
const T& member(const EstimationParams& p, size_t index)
{
    return *reinterpret_cast<const T*>(reinterpret_cast<const char*>(&p) + kOffsets[index]);
}

void checkIndex(size_t index)
{
    if (index >= (size_t)PARAM_COUNT)
        CV_Error_(Error::StsOutOfRange, ("parameter index %zu is out of range: there are %d parameters", index,
                                         (int)PARAM_COUNT));
}

//! The first problem of a parameter set: which parameter, the cv::Error code, the message.
struct Problem
{
    int index = -1;
    int code = Error::StsOk;
    std::string message;
};

Problem problem(int index, int code, const std::string& message)
{
    Problem p;
    p.index = index;
    p.code = code;
    p.message = message;
    return p;
}

std::string num(double v)
{
    return format("%g", v);
}

//! "in [lo, hi]", "> lo", "<= hi", ... as the table's range of parameter i reads.
std::string rangeText(const ParamInfo& info)
{
    const bool hasLo = std::isfinite(info.minValue), hasHi = std::isfinite(info.maxValue);
    if (hasLo && hasHi)
        return "in " + std::string(info.minExclusive ? "(" : "[") + num(info.minValue) + ", " + num(info.maxValue) +
               (info.maxExclusive ? ")" : "]");
    if (hasLo)
        return std::string(info.minExclusive ? "> " : ">= ") + num(info.minValue);
    return std::string(info.maxExclusive ? "< " : "<= ") + num(info.maxValue);
}

bool inRange(const ParamInfo& info, double v)
{
    const bool loOk = info.minExclusive ? v > info.minValue : v >= info.minValue;
    const bool hiOk = info.maxExclusive ? v < info.maxValue : v <= info.maxValue;
    return loOk && hiOk;
}

//! Parameter i alone: finite, within its range (an enum: one of its values).
Problem checkOne(const EstimationParams& params, int i)
{
    const ParamInfo& info = kParams[i];
    const double v = getParam(params, (size_t)i);
    if (info.type == PARAM_TYPE_BOOL)
        return Problem();
    if (!std::isfinite(v))
        return problem(i, Error::StsBadArg, format("parameter %s must be a finite number, got %g", info.flag, v));
    if (inRange(info, v))
        return Problem();
    if (info.type == PARAM_TYPE_ENUM)
    {
        std::string names;
        int value = 0;
        for (const char* c = info.choices; *c; ++value)
        {
            const char* end = std::strchr(c, '|');
            const std::string word = end ? std::string(c, end) : std::string(c);
            names += (value ? (end ? ", " : " or ") : "") + format("%d (%s)", value, word.c_str());
            c = end ? end + 1 : c + word.size();
        }
        return problem(i, Error::StsOutOfRange,
                       format("parameter %s must be %s, got %d", info.flag, names.c_str(), (int)v));
    }
    if (info.type == PARAM_TYPE_INT)
        return problem(i, Error::StsOutOfRange,
                       format("parameter %s must be %s, got %d", info.flag, rangeText(info).c_str(), (int)v));
    return problem(i, Error::StsOutOfRange,
                   format("parameter %s must be %s, got %g", info.flag, rangeText(info).c_str(), v));
}

//! The rules between parameters, checked once the parameter @p i they name is checked alone.
Problem checkPairs(const EstimationParams& p, int i)
{
    switch (i)
    {
    case ID_cannyHigh:
        if (p.cannyLow > p.cannyHigh)
            return problem(ID_cannyLow, Error::StsBadArg,
                           format("parameter canny-low (%g) must not exceed canny-high (%g)", p.cannyLow, p.cannyHigh));
        break;
    case ID_pMax:
        if (p.pMax < p.pMin)
            return problem(ID_pMax, Error::StsBadArg,
                           format("parameter p-max (%g) must not be smaller than p-min (%g)", p.pMax, p.pMin));
        break;
    case ID_pStep:
        if ((p.pMax - p.pMin) / p.pStep > 10000.0)
            return problem(ID_pStep, Error::StsOutOfRange,
                           format("parameter p-step %g makes more than 10000 values of p in [%g, %g]", p.pStep, p.pMin,
                                  p.pMax));
        break;
    default: break;
    }
    return Problem();
}

Problem firstProblem(const EstimationParams& params)
{
    for (int i = 0; i < PARAM_COUNT; ++i)
    {
        Problem p = checkOne(params, i);
        if (p.index < 0)
            p = checkPairs(params, i);
        if (p.index >= 0)
            return p;
    }
    return Problem();
}

} // namespace

size_t paramCount() { return (size_t)PARAM_COUNT; }

const ParamInfo& paramInfo(size_t index)
{
    checkIndex(index);
    return kParams[index];
}

int findParam(const String& name)
{
    for (int i = 0; i < PARAM_COUNT; ++i)
        if (name == kParams[i].name || name == kParams[i].flag || name == kParams[i].cName)
            return i;
    return -1;
}

double getParam(const EstimationParams& params, size_t index)
{
    checkIndex(index);
    switch (kParams[index].type)
    {
    case PARAM_TYPE_DOUBLE: return member<double>(params, index);
    case PARAM_TYPE_BOOL: return member<bool>(params, index) ? 1.0 : 0.0;
    default: return (double)member<int>(params, index);
    }
}

void setParam(EstimationParams& params, size_t index, double value)
{
    checkIndex(index);
    switch (kParams[index].type)
    {
    case PARAM_TYPE_DOUBLE: member<double>(params, index) = value; break;
    case PARAM_TYPE_BOOL: member<bool>(params, index) = value != 0.0; break;
    default:
        // Out of the range of an int: a value that validate() refuses, never undefined behaviour.
        member<int>(params, index) =
            std::isnan(value) ? INT_MIN : (int)std::max(std::min(value, (double)INT_MAX), (double)INT_MIN);
        break;
    }
}

bool validateParams(const EstimationParams& params, String* badName, String* message, int* errorCode)
{
    const Problem p = firstProblem(params);
    if (badName)
        *badName = p.index >= 0 ? String(kParams[p.index].name) : String();
    if (message)
        *message = p.message;
    if (errorCode)
        *errorCode = p.code;
    return p.index < 0;
}

void EstimationParams::validate() const
{
    const Problem p = firstProblem(*this);
    if (p.index >= 0)
        CV_Error(p.code, p.message);
}

void EstimationParams::write(FileStorage& fs) const
{
    for (int i = 0; i < PARAM_COUNT; ++i)
    {
        if (kParams[i].type == PARAM_TYPE_DOUBLE)
            fs << kParams[i].name << member<double>(*this, (size_t)i);
        else
            fs << kParams[i].name << (int)getParam(*this, (size_t)i);
    }
}

void EstimationParams::read(const FileNode& node)
{
    if (!node.isMap())
        CV_Error(Error::StsParseError, "EstimationParams: expected a map of parameters keyed by their field names");
    EstimationParams p = *this;
    for (int i = 0; i < PARAM_COUNT; ++i)
    {
        const ParamInfo& info = kParams[i];
        const FileNode n = node[info.name];
        if (n.empty())
            continue;
        double v = 0;
        if (n.isInt() || n.isReal())
            v = (double)n;
        else if (info.type == PARAM_TYPE_ENUM && n.isString())
        {
            // ld_correct's word for the value ("ceres") is accepted too.
            const std::string word = (std::string)n;
            int value = 0;
            bool found = false;
            for (const char* c = info.choices; *c && !found; ++value)
            {
                const char* end = std::strchr(c, '|');
                const size_t len = end ? (size_t)(end - c) : std::strlen(c);
                found = word.size() == len && word.compare(0, len, c, len) == 0;
                v = value;
                c += len + (end ? 1 : 0);
            }
            if (!found)
                CV_Error_(Error::StsParseError, ("EstimationParams: '%s' is not a value of %s (%s)", word.c_str(),
                                                 info.name, info.choices));
        }
        else
            CV_Error_(Error::StsParseError, ("EstimationParams: %s must be a number", info.name));
        if (info.type != PARAM_TYPE_DOUBLE && v != std::floor(v))
            CV_Error_(Error::StsParseError, ("EstimationParams: %s must be an integer, got %g", info.name, v));
        if (info.type == PARAM_TYPE_BOOL && v != 0 && v != 1)
            CV_Error_(Error::StsParseError, ("EstimationParams: %s must be 0 or 1, got %g", info.name, v));
        setParam(p, (size_t)i, v);
    }
    const Problem bad = firstProblem(p);
    if (bad.index >= 0)
        CV_Error_(bad.code, ("EstimationParams: %s: %s", kParams[bad.index].name, bad.message.c_str()));
    *this = p;
}

String distortionModelName(int kind)
{
    switch (kind)
    {
    case MODEL_K1: return "k1";
    case MODEL_K1_CENTER: return "k1-center";
    case MODEL_K1K2_CENTER: return "k1k2-center";
    case MODEL_K1K2: return "k1k2";
    default: return "unknown";
    }
}

void write(FileStorage& fs, const String& name, const EstimationParams& params)
{
    fs.startWriteStruct(name, FileNode::MAP);
    params.write(fs);
    fs.endWriteStruct();
}

void read(const FileNode& node, EstimationParams& params, const EstimationParams& defaultValue)
{
    if (node.empty())
    {
        params = defaultValue;
        return;
    }
    EstimationParams p = defaultValue;
    p.read(node);
    params = p;
}

namespace detail {

void checkImageSize(Size imageSize, const char* argName)
{
    if (imageSize.width < 8 || imageSize.height < 8)
        CV_Error_(Error::StsBadSize, ("%s is %dx%d; ld needs at least 8x8 pixels", argName, imageSize.width,
                                      imageSize.height));
    if ((double)imageSize.width * imageSize.height > 1e9)
        CV_Error_(Error::StsBadSize, ("%s is %dx%d; ld handles at most 1e9 pixels", argName, imageSize.width,
                                      imageSize.height));
}

std::vector<Point2f> readPoints(InputArray points, const char* argName)
{
    Mat m = points.getMat();
    std::vector<Point2f> out;
    if (m.empty())
        return out;
    if (m.checkVector(2, CV_32F, true) >= 0)
        m.reshape(2, (int)(m.total() * m.channels() / 2)).copyTo(out);
    else if (m.checkVector(2, CV_64F, true) >= 0)
        m.reshape(2, (int)(m.total() * m.channels() / 2)).convertTo(out, CV_32FC2);
    else
        CV_Error_(Error::StsUnsupportedFormat, ("%s must hold 2-D points (vector<Point2f>, CV_32FC2 or Nx2), got %s",
                                                argName, typeToString(m.type()).c_str()));
    return out;
}

std::vector<float> readScalars(InputArray values, const char* argName)
{
    Mat m = values.getMat();
    std::vector<float> out;
    if (m.empty())
        return out;
    if (m.channels() != 1 || (m.depth() != CV_32F && m.depth() != CV_64F) || (m.rows != 1 && m.cols != 1))
        CV_Error_(Error::StsUnsupportedFormat, ("%s must be a vector of float or double, got %s of size %dx%d",
                                                argName, typeToString(m.type()).c_str(), m.rows, m.cols));
    m.reshape(1, (int)m.total()).convertTo(out, CV_32F);
    return out;
}

} // namespace detail

} // namespace ld
} // namespace cv
