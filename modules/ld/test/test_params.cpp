// The table of estimation parameters (src/params_table.hpp) and what is generated from it: the
// defaults, paramInfo(), validateParams(), and EstimationParams' cv::FileStorage support.
#include "test_precomp.hpp"


#include <cmath>
#include <cstring>
#include <set>
#include <string>

namespace opencv_test {
namespace {

TEST(Params, DefaultsAreThePapers)
{
    const EstimationParams p;
    EXPECT_EQ(p.cannySigma, 2.0);
    EXPECT_EQ(p.cannyLow, 0.7);
    EXPECT_EQ(p.cannyHigh, 0.8);
    EXPECT_TRUE(p.subpixelEdges);
    EXPECT_EQ(p.maxDistance, 3.0);
    EXPECT_EQ(p.maxAngle, 2.0);
    EXPECT_EQ(p.maxLines, 30);
    EXPECT_EQ(p.angleStep, 0.1);
    EXPECT_EQ(p.distanceStep, 1.0);
    EXPECT_EQ(p.pMin, 0.0);
    EXPECT_EQ(p.pMax, 3.0);
    EXPECT_EQ(p.pStep, 0.1);
    EXPECT_EQ(p.minLength, 5);
    EXPECT_EQ(p.minAngleSep, 2.0);
    EXPECT_EQ(p.minDistanceSep, 20.0);
    EXPECT_TRUE(p.fastSearch);
    EXPECT_EQ(p.refineMethod, REFINE_NEWTON);
    EXPECT_EQ(p.model, MODEL_K1);
    EXPECT_TRUE(p.extendStrongLenses); // not the paper's: k2 and the centre too for strong lenses
    EXPECT_EQ(p.newtonStep, 1e-4);
    EXPECT_EQ(p.newtonTolerance, 1e-8);
    EXPECT_EQ(p.refineTolerance, p.newtonTolerance);
    EXPECT_EQ(p.maxIterations, 100);
    EXPECT_EQ(p.crossCheckTolerance, 1e-4);
    EXPECT_NO_THROW(p.validate());
}

TEST(Params, TableDescribesEveryField)
{
    ASSERT_EQ(paramCount(), 25u);
    const EstimationParams defaults;
    std::set<std::string> names, flags, cNames;
    int lastStage = PARAM_STAGE_EDGES;
    for (size_t i = 0; i < paramCount(); ++i)
    {
        const ParamInfo& info = paramInfo(i);
        SCOPED_TRACE(info.name);
        EXPECT_TRUE(names.insert(info.name).second);
        EXPECT_TRUE(flags.insert(info.flag).second);
        EXPECT_TRUE(cNames.insert(info.cName).second);
        EXPECT_GE(info.stage, lastStage) << "the table is grouped by stage";
        lastStage = info.stage;
        EXPECT_EQ(getParam(defaults, i), info.defaultValue);
        EXPECT_LE(std::strlen(info.help), 52u) << "ld_correct --help aligns 52 characters";
        EXPECT_EQ(findParam(info.name), (int)i);
        EXPECT_EQ(findParam(info.flag), (int)i);
        EXPECT_EQ(findParam(info.cName), (int)i);
        EXPECT_EQ(info.type == PARAM_TYPE_ENUM, info.choices[0] != '\0');
        // the default is valid, and so are the ends of the range that belong to it (alone)
        EXPECT_TRUE(info.defaultValue >= info.minValue && info.defaultValue <= info.maxValue);
    }
    EXPECT_EQ(findParam("no-such-parameter"), -1);
    EXPECT_THROW(paramInfo(paramCount()), cv::Exception);
    const ParamInfo& rt = paramInfo((size_t)findParam("refineTolerance"));
    EXPECT_STREQ(rt.flag, "refine-tolerance");
    EXPECT_STREQ(rt.cName, "refine_tolerance");
    EXPECT_EQ(rt.stage, PARAM_STAGE_REFINEMENT);
    const ParamInfo& sp = paramInfo((size_t)findParam("subpixelEdges"));
    EXPECT_STREQ(sp.flag, "pixel-edges");
    EXPECT_EQ(sp.type, PARAM_TYPE_BOOL);
    const int es = findParam("extendStrongLenses");
    ASSERT_EQ(es, findParam("model") + 1) << "right after model, as in EstimationParams";
    const ParamInfo& esi = paramInfo((size_t)es);
    EXPECT_STREQ(esi.flag, "one-parameter");
    EXPECT_STREQ(esi.cName, "extend_strong_lenses");
    EXPECT_EQ(esi.type, PARAM_TYPE_BOOL);
    EXPECT_EQ(esi.stage, PARAM_STAGE_REFINEMENT);
    EXPECT_EQ(esi.defaultValue, 1.0);
    EXPECT_EQ(findParam("one-parameter"), es);
}

TEST(Params, SetAndGetThroughTheTable)
{
    EstimationParams p;
    setParam(p, (size_t)findParam("maxLines"), 17);
    setParam(p, (size_t)findParam("cannySigma"), 1.25);
    setParam(p, (size_t)findParam("fastSearch"), 0);
    setParam(p, (size_t)findParam("one-parameter"), 0);
    setParam(p, (size_t)findParam("model"), MODEL_K1K2_CENTER);
    setParam(p, (size_t)findParam("min-length"), 1e30); // clamped into an int, then refused
    EXPECT_EQ(p.maxLines, 17);
    EXPECT_EQ(p.cannySigma, 1.25);
    EXPECT_FALSE(p.fastSearch);
    EXPECT_FALSE(p.extendStrongLenses);
    EXPECT_EQ(p.model, MODEL_K1K2_CENTER);
    EXPECT_EQ(getParam(p, (size_t)findParam("maxLines")), 17.0);
    EXPECT_EQ(getParam(p, (size_t)findParam("fastSearch")), 0.0);
    EXPECT_EQ(getParam(p, (size_t)findParam("extendStrongLenses")), 0.0);
    String bad;
    EXPECT_TRUE(validateParams(EstimationParams(), &bad));
    EXPECT_TRUE(bad.empty());
}

struct BadCase
{
    const char* name;  // field
    double value;
    int code;
    const char* badName; // the parameter named (a pair rule may name the other one)
    const char* text;    // in the message
};

TEST(Params, ValidateNamesTheBadParameter)
{
    const BadCase cases[] = {
        { "cannySigma", NAN, Error::StsBadArg, "cannySigma", "parameter canny-sigma must be a finite number" },
        { "cannySigma", 0.0, Error::StsOutOfRange, "cannySigma", "parameter canny-sigma must be in [0.001, 100]" },
        { "cannyHigh", 1.0, Error::StsOutOfRange, "cannyHigh", "parameter canny-high must be in [0, 1)" },
        { "cannyLow", 0.9, Error::StsBadArg, "cannyLow", "canny-low (0.9) must not exceed canny-high (0.8)" },
        { "maxLines", 0, Error::StsOutOfRange, "maxLines", "max-lines must be in [1, 10000], got 0" },
        { "pMin", -0.5, Error::StsOutOfRange, "pMin", "p-min must be > -0.5" },
        { "pMax", -0.1, Error::StsBadArg, "pMax", "p-max (-0.1) must not be smaller than p-min (0)" },
        { "pMax", 101, Error::StsOutOfRange, "pMax", "p-max must be <= 100" },
        { "pStep", 0.0, Error::StsOutOfRange, "pStep", "p-step must be > 0" },
        { "pStep", 1e-9, Error::StsOutOfRange, "pStep", "makes more than 10000 values of p" },
        { "minLength", 1, Error::StsOutOfRange, "minLength", "min-length must be >= 2, got 1" },
        { "refineMethod", 7, Error::StsOutOfRange, "refineMethod", "parameter refine must be 0 (newton)" },
        { "model", -1, Error::StsOutOfRange, "model", "2 (k1k2-center) or 3 (k1k2), got -1" },
        { "refineTolerance", 2.0, Error::StsOutOfRange, "refineTolerance", "refine-tolerance must be in [0, 1]" },
        { "crossCheckTolerance", INFINITY, Error::StsBadArg, "crossCheckTolerance", "cross-check-tolerance" },
    };
    for (const BadCase& c : cases)
    {
        SCOPED_TRACE(std::string(c.name) + " = " + std::to_string(c.value));
        EstimationParams p;
        setParam(p, (size_t)findParam(c.name), c.value);
        String bad, message;
        int code = 0;
        EXPECT_FALSE(validateParams(p, &bad, &message, &code));
        EXPECT_EQ(bad, c.badName);
        EXPECT_EQ(code, c.code);
        EXPECT_NE(message.find(c.text), std::string::npos) << message;
        try
        {
            p.validate();
            ADD_FAILURE() << "validate() accepted it";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_EQ(e.code, c.code);
            EXPECT_EQ(e.err, message);
        }
    }
}

std::string roundTrip(const EstimationParams& in, const char* ext, EstimationParams& out)
{
    FileStorage w(std::string("params") + ext, FileStorage::WRITE | FileStorage::MEMORY);
    w << "params" << in;
    const std::string text = w.releaseAndGetString();
    FileStorage r(text, FileStorage::READ | FileStorage::MEMORY);
    r["params"] >> out;
    return text;
}

TEST(Params, FileStorageRoundTrip)
{
    EstimationParams p;
    p.cannySigma = 1.5;
    p.subpixelEdges = false;
    p.maxLines = 12;
    p.pMin = -0.25;
    p.fastSearch = false;
    p.refineMethod = REFINE_BOTH;
    p.model = MODEL_K1_CENTER;
    p.extendStrongLenses = false;
    p.refineTolerance = 1e-10;
    p.crossCheckTolerance = 0.125;
    for (const char* ext : { ".yml", ".json", ".xml" })
    {
        SCOPED_TRACE(ext);
        EstimationParams q;
        const std::string text = roundTrip(p, ext, q);
        for (size_t i = 0; i < paramCount(); ++i)
        {
            EXPECT_EQ(getParam(q, i), getParam(p, i)) << paramInfo(i).name;
            EXPECT_NE(text.find(paramInfo(i).name), std::string::npos) << "keyed by the field name";
        }
    }
}

TEST(Params, FileStorageMissingKeysKeepTheirDefaults)
{
    FileStorage r("%YAML:1.0\nparams:\n  maxLines: 7\n  refineMethod: ceres\n",
                  FileStorage::READ | FileStorage::MEMORY);
    EstimationParams p;
    r["params"] >> p;
    EXPECT_EQ(p.maxLines, 7);
    EXPECT_EQ(p.refineMethod, REFINE_CERES); // ld_correct's word for the value
    const EstimationParams defaults;
    for (size_t i = 0; i < paramCount(); ++i)
    {
        const std::string name = paramInfo(i).name;
        if (name != "maxLines" && name != "refineMethod")
        {
            EXPECT_EQ(getParam(p, i), getParam(defaults, i)) << name;
        }
    }
    EstimationParams absent;
    absent.maxLines = 99;
    r["no-such-node"] >> absent;
    EXPECT_EQ(absent.maxLines, 30) << "a missing node reads as the defaults";
}

TEST(Params, FileStorageRefusesBadValuesNamingThem)
{
    const struct
    {
        const char* yaml;
        int code;
        const char* text;
    } cases[] = {
        { "cannySigma: -1", Error::StsOutOfRange, "cannySigma: parameter canny-sigma must be in [0.001, 100]" },
        { "maxLines: 2.5", Error::StsParseError, "maxLines must be an integer" },
        { "pStep: fine", Error::StsParseError, "pStep must be a number" },
        { "fastSearch: 2", Error::StsParseError, "fastSearch must be 0 or 1" },
        { "extendStrongLenses: -1", Error::StsParseError, "extendStrongLenses must be 0 or 1" },
        { "model: k3", Error::StsParseError, "'k3' is not a value of model" },
        { "cannyLow: 0.95", Error::StsBadArg, "cannyLow: parameter canny-low (0.95) must not exceed canny-high" },
    };
    for (const auto& c : cases)
    {
        SCOPED_TRACE(c.yaml);
        FileStorage r(std::string("%YAML:1.0\nparams:\n  ") + c.yaml + "\n", FileStorage::READ | FileStorage::MEMORY);
        EstimationParams p;
        p.maxDistance = 4.0;
        try
        {
            p.read(r["params"]);
            ADD_FAILURE() << "read() accepted it";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_EQ(e.code, c.code);
            EXPECT_NE(e.err.find(c.text), std::string::npos) << e.err;
        }
        EXPECT_EQ(p.maxDistance, 4.0) << "a failed read changes nothing";
        EXPECT_EQ(p.cannySigma, 2.0);
    }
    FileStorage notMap("%YAML:1.0\nparams: 3\n", FileStorage::READ | FileStorage::MEMORY);
    EstimationParams p;
    EXPECT_THROW(notMap["params"] >> p, cv::Exception);
}

} // namespace
} // namespace opencv_test
