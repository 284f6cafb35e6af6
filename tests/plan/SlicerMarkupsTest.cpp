// 3D Slicer files: markups read as targets, the path and points written back, the path's
// resampling and the needle channel as a tube mesh.
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/MeshWriter.h"
#include "needleplan/plan/PathResampling.h"
#include "needleplan/plan/SlicerMarkups.h"
#include "needleplan/plan/TubeMesh.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <unistd.h>

using namespace needleplan;
using nlohmann::json;
namespace fs = std::filesystem;

namespace
{
    std::string dataPath(const std::string &name)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data/" + name;
    }

    /** A fresh directory for this test's files. */
    fs::path scratch(const std::string &name)
    {
        const fs::path d = fs::temp_directory_path() / ("needleplan-slicer-" + std::to_string(getpid()) + "-" + name);
        fs::remove_all(d);
        fs::create_directories(d);
        return d;
    }

    bool sameBits(double a, double b)
    {
        return std::memcmp(&a, &b, sizeof a) == 0;
    }

    bool sameBits(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        return sameBits(a.x(), b.x()) && sameBits(a.y(), b.y()) && sameBits(a.z(), b.z());
    }

    json slicerFile()
    {
        std::ifstream in(dataPath("targets_lps.mrk.json"));
        return json::parse(in);
    }

    /** The message parsing \e doc raises ("no error" if none). */
    std::string readError(const std::string &text)
    {
        try
        {
            parseMarkupsPoints(text, CoordinateSystem::RAS, "t.mrk.json");
        }
        catch (const MarkupsError &e)
        {
            return e.what();
        }
        return "no error";
    }

    std::string readError(const std::function<void(json &)> &edit)
    {
        json doc = slicerFile();
        edit(doc);
        return readError(doc.dump());
    }

    std::vector<Eigen::Vector3d> randomPoints(std::mt19937 &rng, std::size_t n, double scale)
    {
        std::uniform_real_distribution<double> u(-scale, scale);
        std::vector<Eigen::Vector3d> points(n);
        for (Eigen::Vector3d &p : points)
            p = {u(rng), u(rng), u(rng)};
        return points;
    }
}  // namespace

// ------------------------------------------------------------------ reading

TEST(SlicerMarkups, ReadsAFileAsSlicerWritesIt)
{
    const auto lps = readMarkupsPoints(dataPath("targets_lps.mrk.json"), CoordinateSystem::LPS);
    ASSERT_EQ(lps.size(), 3u);
    EXPECT_EQ(lps[0].label, "T1");
    EXPECT_EQ(lps[1].label, "T2");
    EXPECT_EQ(lps[2].label, "lesion-3");
    // In the file's own frame the positions are the file's numbers.
    EXPECT_TRUE(sameBits(lps[0].position, Eigen::Vector3d(-12.345678901234567, 34.5, -56.25)));
    EXPECT_TRUE(sameBits(lps[1].position, Eigen::Vector3d(8.125, 40.03125, -61.7)));

    // Into RAS: x and y negated.
    const auto ras = readMarkupsPoints(dataPath("targets_lps.mrk.json"), CoordinateSystem::RAS);
    EXPECT_TRUE(sameBits(ras[0].position, Eigen::Vector3d(12.345678901234567, -34.5, -56.25)));
    EXPECT_TRUE(sameBits(ras[1].position, Eigen::Vector3d(-8.125, -40.03125, -61.7)));
}

TEST(SlicerMarkups, TheRasAndLpsFilesOfTheSamePointsAgree)
{
    for (CoordinateSystem frame : {CoordinateSystem::RAS, CoordinateSystem::LPS})
    {
        const auto a = readMarkupsPoints(dataPath("targets_lps.mrk.json"), frame);
        const auto b = readMarkupsPoints(dataPath("targets_ras.mrk.json"), frame);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i)
        {
            EXPECT_EQ(a[i].label, b[i].label);
            EXPECT_EQ(a[i].position, b[i].position) << toString(frame) << " point " << i;
        }
    }
}

TEST(SlicerMarkups, DefaultsFollowTheSchema)
{
    json doc = slicerFile();
    auto &markup = doc["markups"][0];
    markup.erase("coordinateSystem");  // LPS by default
    markup.erase("coordinateUnits");   // mm by default
    for (auto &cp : markup["controlPoints"])
        cp.erase("positionStatus");  // defined by default
    markup["type"] = "Curve";        // any point-bearing type
    const auto points = parseMarkupsPoints(doc.dump(), CoordinateSystem::RAS);
    EXPECT_EQ(points[0].position, Eigen::Vector3d(12.345678901234567, -34.5, -56.25));

    doc["markups"][0]["coordinateUnits"] = json::array({"mm", "UCUM", "millimeter"});  // a coded entry
    EXPECT_EQ(parseMarkupsPoints(doc.dump(), CoordinateSystem::RAS).size(), 3u);
}

TEST(SlicerMarkups, AnySchema1xyIsReadAsSlicerReadsIt)
{
    const auto schemaError = [](const std::string &schema) {
        return readError([&schema](json &d) { d["@schema"] = schema; });
    };
    const std::string base = "https://example.org/Schema/markups-schema-v";
    for (const std::string accepted : {"1.0.3.json#", "1.0.3.json", "1.12.40.json###", "1.0.0.JSON#"})
        EXPECT_EQ(schemaError(base + accepted), "no error") << accepted;
    EXPECT_EQ(schemaError("MARKUPS-SCHEMA-V1.1.0.json"), "no error");
    const std::string stem = "https://example.org/Schema/markups-schema-";
    for (const std::string refused :
         {"v2.0.3.json#", "v1.0.json#", "v1..3.json", "v1.0.3.jsonx", "v1.0.3.json#x", "v1.a.3.json", "1.0.3.json"})
        EXPECT_NE(schemaError(stem + refused).find("not a Slicer markups schema 1.x.y"), std::string::npos) << refused;
    // std::regex's matcher recursed once per character: a long id overflowed the stack.
    const std::string longId(200000, 'x');
    EXPECT_NE(schemaError(longId).find("field '@schema': is \"xxx"), std::string::npos);
    EXPECT_EQ(schemaError(longId + "markups-schema-v1.0.3.json#"), "no error");
}

TEST(SlicerMarkups, ErrorsNameTheFieldAndTheFile)
{
    EXPECT_EQ(readError("{\"@schema\": 1,"),
              "markups file 't.mrk.json': malformed JSON at '@schema': parse error at line 1, column 15: syntax "
              "error while parsing object key - "
              "unexpected end of input; expected string literal");
    EXPECT_EQ(readError("[1, 2]"), "markups file 't.mrk.json': the document must be an object");
    EXPECT_EQ(readError([](json &d) { d.erase("@schema"); }),
              "markups file 't.mrk.json': missing field '@schema' (a Slicer markups file names its schema)");
    EXPECT_NE(readError([](json &d) { d["@schema"] = "https://example.org/plan.json"; })
                .find("field '@schema': is \"https://example.org/plan.json\", not a Slicer markups schema 1.x.y"),
              std::string::npos);
    EXPECT_EQ(readError([](json &d) { d.erase("markups"); }), "markups file 't.mrk.json': missing field 'markups'");
    EXPECT_EQ(readError([](json &d) { d["markups"] = json::array(); }),
              "markups file 't.mrk.json': field 'markups': has no markups");
    EXPECT_EQ(readError([](json &d) { d["markups"].push_back(d["markups"][0]); }),
              "markups file 't.mrk.json': field 'markups': has 2 markups; needleplan reads a file with one, as "
              "Slicer writes it");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["type"] = "ROI"; }),
              "markups file 't.mrk.json': field 'markups[0].type': is \"ROI\"; needleplan reads the points of a "
              "Fiducial (point list), Line, Angle, Curve or ClosedCurve");
    EXPECT_EQ(
        readError([](json &d) { d["markups"][0]["coordinateSystem"] = "IJK"; }),
        "markups file 't.mrk.json': field 'markups[0].coordinateSystem': must be \"RAS\" or \"LPS\", not \"IJK\"");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["coordinateUnits"] = "um"; }),
              "markups file 't.mrk.json': field 'markups[0].coordinateUnits': must be \"mm\" (needleplan's unit), "
              "not \"um\"");
    // A coded entry is three strings, as the schema has it.
    EXPECT_EQ(readError([](json &d) {
                  d["markups"][0]["coordinateUnits"] = json::array({"mm", 5});
              }),
              "markups file 't.mrk.json': field 'markups[0].coordinateUnits': must be \"mm\" or a coded entry of 3 "
              "strings [\"mm\", \"UCUM\", \"millimeter\"]");
    EXPECT_EQ(readError([](json &d) {
                  d["markups"][0]["coordinateUnits"] = json::array({"mm", "UCUM", 5});
              }),
              "markups file 't.mrk.json': field 'markups[0].coordinateUnits[2]': must be a string");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"] = json::array(); }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints': a markups file with no points");
    EXPECT_EQ(readError([](json &d) { d["markups"][0].erase("controlPoints"); }),
              "markups file 't.mrk.json': missing field 'markups[0].controlPoints' (a markups file with no points)");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"][1]["position"] = json::array({1.0, 2.0}); }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints[1].position': must be 3 numbers [x, y, z], "
              "not 2");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"][1]["position"][2] = "7"; }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints[1].position[2]': must be a number");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"][2].erase("position"); }),
              "markups file 't.mrk.json': missing field 'markups[0].controlPoints[2].position'");
    // Slicer writes an unplaced point with an empty string for its position.
    EXPECT_EQ(readError([](json &d) {
                  d["markups"][0]["controlPoints"][2]["positionStatus"] = "undefined";
                  d["markups"][0]["controlPoints"][2]["position"] = "";
              }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints[2].positionStatus': is \"undefined\", not "
              "\"defined\" (place the point in Slicer or delete it)");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"][2]["label"] = "T1"; }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints[2].label': \"T1\" is also the label of "
              "controlPoints[0]");
    EXPECT_EQ(readError([](json &d) { d["markups"][0]["controlPoints"][0]["label"] = ""; }),
              "markups file 't.mrk.json': field 'markups[0].controlPoints[0].label': is empty; every point needs a "
              "label");
}

TEST(SlicerMarkups, NonFiniteAndRepeatedValuesInTheTextNameTheField)
{
    std::string text = slicerFile().dump();
    const std::string at = "-56.25";
    ASSERT_NE(text.find(at), std::string::npos);
    std::string overflow = text;
    overflow.replace(overflow.find(at), at.size(), "1e999");
    EXPECT_EQ(readError(overflow), "markups file 't.mrk.json': field 'markups[0].controlPoints[0].position[2]': "
                                   "must be a finite number (number overflow parsing '1e999')");
    std::string nan = text;
    nan.replace(nan.find(at), at.size(), "NaN");
    EXPECT_NE(readError(nan).find("malformed JSON at 'markups[0].controlPoints[0].position[2]'"), std::string::npos);
    std::string twice = text;
    twice.replace(twice.find("\"type\""), 6, "\"type\":\"Curve\",\"type\"");
    EXPECT_EQ(readError(twice), "markups file 't.mrk.json': field 'markups[0].type': appears twice in the same object");
}

TEST(SlicerMarkups, UnreadableFiles)
{
    try
    {
        readMarkupsPoints("/nonexistent/t.mrk.json", CoordinateSystem::RAS);
        FAIL();
    }
    catch (const MarkupsError &e)
    {
        EXPECT_STREQ(e.what(), "markups file '/nonexistent/t.mrk.json': does not exist or is not a file");
    }
    EXPECT_THROW(readMarkupsPoints(fs::temp_directory_path().string(), CoordinateSystem::RAS), MarkupsError);
}

// ------------------------------------------------------------------ selecting

TEST(SlicerMarkups, SelectsByLabelOrNumber)
{
    const auto points = readMarkupsPoints(dataPath("targets_lps.mrk.json"), CoordinateSystem::RAS);
    const auto chosen = selectMarkupsPoints(points, {std::string("lesion-3"), std::size_t(1)}, "targets.points", "f");
    ASSERT_EQ(chosen.size(), 2u);
    EXPECT_EQ(chosen[0].label, "lesion-3");
    EXPECT_EQ(chosen[0].position, points[2].position);
    EXPECT_EQ(chosen[1].label, "T1");

    auto message = [&](const std::vector<MarkupsSelector> &selection) {
        try
        {
            selectMarkupsPoints(points, selection, "targets.points", "f.mrk.json");
        }
        catch (const MarkupsError &e)
        {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message({std::string("T2"), std::string("X")}),
              "field 'targets.points[1]': unknown label \"X\" (markups file 'f.mrk.json' has: T1, T2, lesion-3)");
    EXPECT_EQ(message({std::size_t(4)}),
              "field 'targets.points[0]': point number 4 is not from 1 to 3 (markups file 'f.mrk.json' has 3 points)");
    EXPECT_EQ(message({std::size_t(0)}).substr(0, 48), "field 'targets.points[0]': point number 0 is not");
    EXPECT_EQ(message({std::string("T2"), std::size_t(2)}),
              "field 'targets.points[1]': selects point \"T2\" again (as targets.points[0] does)");
}

// ------------------------------------------------------------------ writing

TEST(SlicerMarkups, WritesTheFieldsSlicerNeeds)
{
    std::mt19937 rng(7);
    const auto path = randomPoints(rng, 40, 80.0);
    std::vector<MarkupsPoint> points{{"port", path.front()}, {"T1", path[20]}, {"T2", path.back()}};
    for (CoordinateSystem frame : {CoordinateSystem::RAS, CoordinateSystem::LPS})
    {
        const json curve = json::parse(markupsCurveJson(path, frame));
        const json list = json::parse(markupsPointListJson(points, frame));
        for (const auto &[doc, type, count] :
             {std::tuple<const json &, const char *, std::size_t>{curve, "Curve", path.size()},
              std::tuple<const json &, const char *, std::size_t>{list, "Fiducial", points.size()}})
        {
            SCOPED_TRACE(std::string(type) + " in " + toString(frame));
            EXPECT_EQ(doc.at("@schema"), "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/"
                                         "Markups/Resources/Schema/markups-schema-v1.0.3.json#");
            ASSERT_EQ(doc.at("markups").size(), 1u);
            const json &m = doc["markups"][0];
            EXPECT_EQ(m.at("type"), type);
            EXPECT_EQ(m.at("coordinateSystem"), toString(frame));
            EXPECT_EQ(m.at("coordinateUnits"), "mm");
            EXPECT_EQ(m.at("lastUsedControlPointNumber"), count);
            EXPECT_TRUE(m.at("measurements").is_array());
            EXPECT_TRUE(m.at("display").is_object());
            ASSERT_EQ(m.at("controlPoints").size(), count);
            std::set<std::string> ids;
            for (const json &cp : m["controlPoints"])
            {
                ASSERT_EQ(cp.at("position").size(), 3u);
                for (const json &x : cp["position"])
                    EXPECT_TRUE(x.is_number_float() && std::isfinite(x.get<double>()));
                EXPECT_EQ(cp.at("positionStatus"), "defined");
                EXPECT_EQ(cp.at("orientation").size(), 9u);
                EXPECT_TRUE(ids.insert(cp.at("id").get<std::string>()).second);
            }
        }
        EXPECT_EQ(curve["markups"][0].at("curveType"), "linear");
        EXPECT_EQ(list["markups"][0]["controlPoints"][1].at("label"), "T1");
    }
    // The members in the order Slicer 5 writes them, with the node's name (which Slicer reads
    // where it is given, and otherwise takes from the file's name) after the type, as the schema has it.
    const nlohmann::ordered_json ordered =
        nlohmann::ordered_json::parse(markupsPointListJson(points, CoordinateSystem::LPS, "port and targets"));
    EXPECT_EQ(ordered["markups"][0].at("name"), "port and targets");
    std::vector<std::string> keys;
    for (const auto &item : ordered["markups"][0].items())
        keys.push_back(item.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"type", "name", "coordinateSystem", "coordinateUnits", "locked",
                                              "fixedNumberOfControlPoints", "labelFormat", "lastUsedControlPointNumber",
                                              "controlPoints", "measurements", "display"}));
    // Arrays of numbers on one line, as Slicer writes them.
    EXPECT_NE(markupsPointListJson(points, CoordinateSystem::LPS)
                .find("\"orientation\": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0]"),
              std::string::npos);
}

TEST(SlicerMarkups, WrittenFilesReadBackToTheBit)
{
    const fs::path dir = scratch("roundtrip");
    std::mt19937 rng(11);
    const auto path = randomPoints(rng, 200, 150.0);
    std::vector<MarkupsPoint> points;
    for (std::size_t i = 0; i < 5; ++i)
        points.push_back({i == 0 ? "port" : "T" + std::to_string(i), path[i * 40]});
    for (CoordinateSystem frame : {CoordinateSystem::RAS, CoordinateSystem::LPS})
    {
        const std::string curveFile = (dir / "path.mrk.json").string(), listFile = (dir / "points.mrk.json").string();
        writeMarkupsCurve(curveFile, path, frame);
        writeMarkupsPointList(listFile, points, frame);
        const auto curve = readMarkupsPoints(curveFile, frame);
        ASSERT_EQ(curve.size(), path.size());
        for (std::size_t i = 0; i < path.size(); ++i)
        {
            EXPECT_TRUE(sameBits(curve[i].position, path[i])) << i;
            EXPECT_EQ(curve[i].label, "path-" + std::to_string(i + 1));
        }
        // Read into the other frame and converted back: still exact (negation is).
        const CoordinateSystem other = frame == CoordinateSystem::RAS ? CoordinateSystem::LPS : CoordinateSystem::RAS;
        const auto list = readMarkupsPoints(listFile, other);
        ASSERT_EQ(list.size(), points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            EXPECT_EQ(list[i].label, points[i].label);
            EXPECT_TRUE(sameBits(convertCoordinates(list[i].position, other, frame), points[i].position)) << i;
        }
    }
    fs::remove_all(dir);
}

TEST(SlicerMarkups, WritingRefusesWhatTheReaderWould)
{
    const Eigen::Vector3d nan(std::nan(""), 0, 0);
    EXPECT_THROW(markupsCurveJson({Eigen::Vector3d::Zero(), nan}, CoordinateSystem::RAS), std::invalid_argument);
    EXPECT_THROW(markupsCurveJson({Eigen::Vector3d::Zero()}, CoordinateSystem::RAS), std::invalid_argument);
    EXPECT_THROW(markupsPointListJson({}, CoordinateSystem::RAS), std::invalid_argument);
    EXPECT_THROW(markupsPointListJson({{"a", Eigen::Vector3d::Zero()}, {"a", Eigen::Vector3d::Ones()}},
                                      CoordinateSystem::RAS),
                 std::invalid_argument);
    EXPECT_THROW(writeMarkupsPointList("/nonexistent/dir/p.mrk.json", {{"a", Eigen::Vector3d::Zero()}},
                                       CoordinateSystem::RAS),
                 std::runtime_error);
}

// ------------------------------------------------------------------ resampling

TEST(PathResampling, KeepsEveryVertexAndNoGapExceedsTheSpacing)
{
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> spacing(0.05, 3.0);
    for (int trial = 0; trial < 200; ++trial)
    {
        auto polyline = randomPoints(rng, 2 + std::size_t(trial % 17), 40.0);
        if (trial % 5 == 0)
            polyline.insert(polyline.begin() + 1, polyline[1]);  // a repeated vertex
        const double h = trial % 7 == 0 ? 1.0 : spacing(rng);
        const auto out = resamplePolyline(polyline, h);
        // The vertices, bit for bit, in order.
        std::size_t next = 0;
        for (const Eigen::Vector3d &p : out)
            if (next < polyline.size() && sameBits(p, polyline[next]))
                ++next;
        EXPECT_EQ(next, polyline.size()) << "trial " << trial;
        EXPECT_TRUE(sameBits(out.front(), polyline.front()));
        EXPECT_TRUE(sameBits(out.back(), polyline.back()));
        for (std::size_t i = 1; i < out.size(); ++i)
            ASSERT_LE((out[i] - out[i - 1]).norm(), h) << "trial " << trial << " gap " << i;
        // No more points than needed: each segment is cut into ceil(length / h) pieces or one more.
        std::size_t bound = 1;
        for (std::size_t i = 1; i < polyline.size(); ++i)
            bound += std::size_t(std::ceil((polyline[i] - polyline[i - 1]).norm() / h)) + 1;
        EXPECT_LE(out.size(), bound);
    }
}

TEST(PathResampling, SegmentsOfWholeSpacingsAndBadInput)
{
    // A segment exactly 3 spacings long: rounding must not push a gap past the spacing.
    const std::vector<Eigen::Vector3d> line{{0.1, 0.2, 0.3}, {0.1, 0.2, 3.3}};
    for (const auto &out : {resamplePolyline(line, 1.0), resamplePolyline(line, 0.1)})
        for (std::size_t i = 1; i < out.size(); ++i)
            EXPECT_LE((out[i] - out[i - 1]).norm(), out.size() > 10 ? 0.1 : 1.0);
    EXPECT_TRUE(resamplePolyline({}, 1.0).empty());
    EXPECT_EQ(resamplePolyline({Eigen::Vector3d::Ones()}, 1.0).size(), 1u);
    EXPECT_THROW(resamplePolyline(line, 0.0), std::invalid_argument);
    EXPECT_THROW(resamplePolyline(line, std::nan("")), std::invalid_argument);
    EXPECT_THROW(resamplePolyline({Eigen::Vector3d(std::nan(""), 0, 0)}, 1.0), std::invalid_argument);
}

TEST(PathResampling, ArcStepsAreTheFewestWithShortEnoughChords)
{
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> radius(1.0, 300.0), angle(0.0, 2 * 3.141592653589793), spacing(0.01, 5.0);
    for (int trial = 0; trial < 2000; ++trial)
    {
        const double R = radius(rng), theta = angle(rng), h = spacing(rng);
        const std::size_t n = arcSteps(R, theta, h);
        ASSERT_GE(n, 1u);
        EXPECT_LE(2 * R * std::sin(theta / (2 * double(n))), h) << R << " " << theta << " " << h;
        if (n > 1)  // one step fewer would not do (to the margin that absorbs rounding)
            EXPECT_GT(2 * R * std::sin(theta / (2 * double(n - 1))), h * (1 - 1e-6)) << R << " " << theta << " " << h;
        // Points sampled on the arc with n steps: every gap within the spacing.
        Eigen::Vector3d previous(R, 0, 0);
        for (std::size_t k = 1; k <= n; ++k)
        {
            const double a = theta * double(k) / double(n);
            const Eigen::Vector3d p(R * std::cos(a), R * std::sin(a), 0);
            ASSERT_LE((p - previous).norm(), h);
            previous = p;
        }
    }
    EXPECT_EQ(arcSteps(10.0, 3.0, 25.0), 1u);  // no chord of a 10 mm circle is longer than 20 mm
    EXPECT_EQ(arcSteps(10.0, 0.0, 1.0), 1u);
    EXPECT_DOUBLE_EQ(drawnPathSpacing(100.0, 250.0), 1.0);
    EXPECT_DOUBLE_EQ(drawnPathSpacing(20.0, 250.0), 0.4);
    EXPECT_DOUBLE_EQ(drawnPathSpacing(20.0, 0.0), 0.4);
    // A path of a kilometre in millimetres: 100 000 points at most, not a million.
    EXPECT_DOUBLE_EQ(drawnPathSpacing(1.5e5, 1e6), 1e6 / double(kMostDrawnPoints));
    EXPECT_THROW(arcSteps(0.0, 1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(arcSteps(1.0, -1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(arcSteps(1.0, 1.0, 0.0), std::invalid_argument);
}

// ------------------------------------------------------------------ tube mesh

namespace
{
    /** The signed volume enclosed (positive when the triangles face outward). */
    double signedVolume(const TriangleMesh &mesh)
    {
        double v = 0;
        for (const Eigen::Vector3i &t : mesh.triangles)
            v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6;
        return v;
    }

    double distanceToSegment(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        const Eigen::Vector3d ab = b - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        return (a + t * ab - p).norm();
    }

    double distanceToPolyline(const Eigen::Vector3d &p, const std::vector<Eigen::Vector3d> &line)
    {
        double d = (p - line[0]).norm();
        for (std::size_t i = 1; i < line.size(); ++i)
            d = std::min(d, distanceToSegment(p, line[i - 1], line[i]));
        return d;
    }

    /** Every vertex is a cap centre (a centreline point) or at distance r, to 1e-9 r, from a
        centreline point; and never farther than r (to 1e-9) from the centreline itself. */
    void expectRadius(const TriangleMesh &mesh, const std::vector<Eigen::Vector3d> &line, double r)
    {
        for (const Eigen::Vector3d &v : mesh.vertices)
        {
            double best = std::numeric_limits<double>::infinity();
            bool centre = false;
            for (const Eigen::Vector3d &c : line)
            {
                best = std::min(best, std::abs((v - c).norm() - r));
                centre = centre || sameBits(v, c);
            }
            EXPECT_TRUE(centre || best <= 1e-9 * r) << v.transpose() << ": off by " << best;
            EXPECT_LE(distanceToPolyline(v, line), r * (1 + 1e-9));
        }
    }

    std::vector<Eigen::Vector3d> sampledArc(double R, double theta, double h)
    {
        // An arc in the x-z plane starting at the origin heading +z, as an insertion would.
        const std::size_t n = arcSteps(R, theta, h);
        std::vector<Eigen::Vector3d> points;
        for (std::size_t k = 0; k <= n; ++k)
        {
            const double a = theta * double(k) / double(n);
            points.emplace_back(R * (1 - std::cos(a)), 0.0, R * std::sin(a));
        }
        return points;
    }
}  // namespace

TEST(TubeMesh, AStraightTubeIsAClosedPrism)
{
    const double r = 0.25, length = 30;
    const std::vector<Eigen::Vector3d> line{{1, 2, 3}, {1, 2, 3 + length / 2}, {1, 2, 3 + length}};
    const std::size_t sides = 12;
    const TriangleMesh mesh = tubeMesh(line, r, sides);
    EXPECT_EQ(mesh.openEdges(), 0u);
    EXPECT_EQ(mesh.vertices.size(), 3 * sides + 2);
    EXPECT_EQ(mesh.triangles.size(), 2 * 2 * sides + 2 * sides);
    expectRadius(mesh, line, r);
    // Facing outward, enclosing the prism: the polygon's area times the length.
    const double area = double(sides) / 2 * r * r * std::sin(2 * 3.141592653589793 / double(sides));
    EXPECT_NEAR(signedVolume(mesh), area * length, 1e-9 * area * length);
    EXPECT_TRUE(mesh.contains({1, 2, 3 + length / 3}));
    EXPECT_FALSE(mesh.contains({1 + 2 * r, 2, 3 + length / 3}));
}

TEST(TubeMesh, FollowsASampledArcWithoutTwisting)
{
    const double R = 60, r = 0.5;
    const auto line = sampledArc(R, 1.2, drawnPathSpacing(R, 0.0));
    const TriangleMesh mesh = tubeMesh(line, r, 16);
    EXPECT_EQ(mesh.openEdges(), 0u);
    expectRadius(mesh, line, r);
    // Close to the centreline everywhere (the rings lean by half a step's bend at most).
    for (const Eigen::Vector3d &v : mesh.vertices)
    {
        const double d = distanceToPolyline(v, line);
        if (d > 1e-12)
            EXPECT_GE(d, r * (1 - 1e-4));
    }
    // The arc lies in the x-z plane and the frame is transported, not twisted: the ring
    // vertex that starts along the normal keeps a constant y (the arc's binormal axis
    // is y, so the first ring's y offsets stay those of every ring).
    const std::size_t sides = 16;
    for (std::size_t i = 1; i < line.size(); ++i)
        for (std::size_t k = 0; k < sides; ++k)
            EXPECT_NEAR(mesh.vertices[i * sides + k].y(), mesh.vertices[k].y(), 1e-9);
    EXPECT_GT(signedVolume(mesh), 0);
}

TEST(TubeMesh, SharpBendsReversalsAndRepeatedPoints)
{
    const double r = 0.5;
    const std::vector<std::vector<Eigen::Vector3d>> lines{
      {{0, 0, 0}, {0, 0, 10}, {10, 0, 10}},                  // 90 degrees: one tube
      {{0, 0, 0}, {0, 0, 10}, {5, 0, 1}},                    // sharper: two tubes
      {{0, 0, 0}, {0, 0, 10}, {0, 0, 10}, {0, 0, 4}},        // a repeated point and a reversal
      {{0, 0, 0}, {0, 0, 10}, {0, 0, 2}, {3, 0, 12}, {3, 0, 12 + 1e-12}},  // two folds, a near repeat
      {{0, 0, 0}, {1e-3, 0, 0}},                              // short
    };
    for (std::size_t l = 0; l < lines.size(); ++l)
    {
        SCOPED_TRACE("line " + std::to_string(l));
        const TriangleMesh mesh = tubeMesh(lines[l], r, 10);
        EXPECT_EQ(mesh.openEdges(), 0u);
        expectRadius(mesh, lines[l], r);
        EXPECT_GT(signedVolume(mesh), 0);
        // No two ring vertices coincide (cap centres of a fold may: their edges still differ), so
        // a reader that merges equal positions keeps the surface closed.
        std::set<std::array<double, 3>> positions;
        for (const Eigen::Vector3d &v : mesh.vertices)
            if (std::none_of(lines[l].begin(), lines[l].end(),
                             [&](const Eigen::Vector3d &c) { return sameBits(v, c); }))
                EXPECT_TRUE(positions.insert({v.x(), v.y(), v.z()}).second) << v.transpose();
        const fs::path dir = scratch("fold");
        writeMeshFile(mesh, (dir / "fold.stl").string());
        EXPECT_EQ(readMeshFile((dir / "fold.stl").string()).triangles.size(), mesh.triangles.size());
        fs::remove_all(dir);
    }
    EXPECT_THROW(tubeMesh({{0, 0, 0}, {0, 0, 0}}, r), std::invalid_argument);
    EXPECT_THROW(tubeMesh({{0, 0, 0}, {0, 0, 1}}, 0.0), std::invalid_argument);
    EXPECT_THROW(tubeMesh({{0, 0, 0}, {0, 0, 1}}, r, 2), std::invalid_argument);
    EXPECT_THROW(tubeMesh({{0, 0, 0}, {0, 0, std::nan("")}}, r), std::invalid_argument);
}

TEST(MeshFiles, DeclareTheirCoordinateSystemAsSlicerReadsIt)
{
    // Slicer takes a model file without SPACE=... for LPS: a tagged file is placed as written.
    const fs::path dir = scratch("space");
    const TriangleMesh mesh = tubeMesh(sampledArc(40, 0.8, 1.0), 0.5, 16);
    for (const char *name : {"channel.ply", "channel.stl"})
        for (CoordinateSystem frame : {CoordinateSystem::RAS, CoordinateSystem::LPS})
        {
            SCOPED_TRACE(std::string(name) + " in " + toString(frame));
            const std::string file = (dir / name).string();
            writeMeshFile(mesh, file, frame);
            EXPECT_EQ(meshFileCoordinateSystem(file), frame);
            // The tag changes no vertex, and the file still reads as the same closed mesh.
            const TriangleMesh back =
                readMeshFile(file, {{}, 1.0, Eigen::Matrix4d::Identity(), MeshSurface::Solid, frame});
            ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
            EXPECT_EQ(back.vertices.front(), mesh.vertices.front().cast<float>().cast<double>());
        }
    // Slicer reads the PLY tag from a comment: it follows the format line.
    std::ifstream ply(dir / "channel.ply", std::ios::binary);
    std::string header(200, '\0');
    ply.read(&header[0], 200);
    EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\ncomment SPACE=LPS\n", 0), 0u);
    // A binary STL's header must not begin with "solid", which marks an ASCII file.
    std::ifstream stl(dir / "channel.stl", std::ios::binary);
    std::string stlHeader(80, '\0');
    stl.read(&stlHeader[0], 80);
    EXPECT_EQ(stlHeader.rfind("needleplan output. SPACE=LPS", 0), 0u);
    writeMeshFile(mesh, (dir / "untagged.ply").string());
    EXPECT_EQ(meshFileCoordinateSystem((dir / "untagged.ply").string()), std::nullopt);
    fs::remove_all(dir);
}

TEST(MeshFiles, AFileInAnotherCoordinateSystemIsConvertedIntoTheProblemsFirst)
{
    const fs::path dir = scratch("convert");
    const std::string triangle = "v 1 2 3\nv 4 5 6\nv 7 8 10\nf 1 2 3\n";
    // Each format where Slicer writes its tag: an STL's first line (or 80-byte header), a PLY
    // comment, the comment lines an OBJ file begins with.
    const std::vector<std::pair<std::string, std::string>> files{
        {"lps.obj", "# 3D Slicer output. SPACE=LPS\n\n" + triangle},
        {"lps.stl", "solid 3D Slicer output. SPACE=LPS\nfacet normal 0 0 1\nouter loop\nvertex 1 2 3\n"
                    "vertex 4 5 6\nvertex 7 8 10\nendloop\nendfacet\nendsolid\n"},
        {"lps.ply", "ply\nformat ascii 1.0\ncomment SPACE=LPS\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n1 2 3\n4 5 6\n7 8 10\n3 0 1 2\n"}};
    Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
    shift(0, 3) = 100.0;
    for (const auto &[name, text] : files)
    {
        SCOPED_TRACE(name);
        const std::string file = (dir / name).string();
        std::ofstream(file) << text;
        EXPECT_EQ(meshFileCoordinateSystem(file), CoordinateSystem::LPS);
        const MeshImport intoRas{{}, 2.0, shift, MeshSurface::Shell, CoordinateSystem::RAS};
        // x and y negated first, then scaled and moved: (-1, -2, 3) * 2 + (100, 0, 0).
        const TriangleMesh ras = readMeshFile(file, intoRas);
        ASSERT_EQ(ras.vertices.size(), 3u);
        EXPECT_EQ(ras.vertices.front(), Eigen::Vector3d(98, -4, 6));
        // Read into LPS, or without a frame, the numbers are the file's.
        MeshImport intoLps = intoRas;
        intoLps.frame = CoordinateSystem::LPS;
        EXPECT_EQ(readMeshFile(file, intoLps).vertices.front(), Eigen::Vector3d(102, 4, 6));
        intoLps.frame.reset();
        EXPECT_EQ(readMeshFile(file, intoLps).vertices.front(), Eigen::Vector3d(102, 4, 6));
    }
    // The tag only where Slicer (VTK's readers) reads it.
    const auto declared = [&dir](const std::string &name, const std::string &text) {
        std::ofstream((dir / name).string(), std::ios::binary) << text;
        return meshFileCoordinateSystem((dir / name).string());
    };
    // An OBJ's comments are the unbroken run of '#' lines it begins with.
    EXPECT_EQ(declared("late.obj", "v 1 2 3\n# SPACE=LPS\nv 4 5 6\nv 7 8 10\nf 1 2 3\n"), std::nullopt);
    EXPECT_EQ(declared("blank.obj", "# header\n\n# SPACE=LPS\n" + triangle), std::nullopt);
    EXPECT_EQ(declared("crlf.obj", "# a\r\n# SPACE=LPS\r\n" + triangle), CoordinateSystem::LPS);
    // A PLY's first comment with a tag decides.
    EXPECT_EQ(declared("two.ply", "ply\nformat ascii 1.0\ncomment SPACE=LPS\ncomment SPACE=RAS\nend_header\n"),
              CoordinateSystem::LPS);
    // An ASCII STL's whole first line; a binary STL's 80-byte header up to its first NUL.
    EXPECT_EQ(declared("long.stl", "solid " + std::string(90, 'x') + " SPACE=LPS\nendsolid\n"), CoordinateSystem::LPS);
    std::string binary(84, '\0');  // no triangles: 84 bytes
    binary.replace(0, 13, "abc\nSPACE=LPS");
    EXPECT_EQ(declared("newline.stl", binary), CoordinateSystem::LPS);
    binary.replace(0, 16, std::string("abc\0\0\0SPACE=LPS", 16));
    EXPECT_EQ(declared("nul.stl", binary), std::nullopt);
    EXPECT_EQ(declaredCoordinateSystem("SPACE=RAS and SPACE=LPS"), CoordinateSystem::RAS);  // Slicer's precedence
    fs::remove_all(dir);
}

TEST(TubeMesh, WritesPlyAndStlThatReadBack)
{
    const fs::path dir = scratch("tube");
    const double R = 40, r = 0.5;
    const auto line = sampledArc(R, 0.8, drawnPathSpacing(R, 0.0));
    const TriangleMesh mesh = tubeMesh(line, r, 16);
    for (const char *name : {"channel.ply", "channel.stl", "CHANNEL.PLY"})
    {
        SCOPED_TRACE(name);
        const std::string file = (dir / name).string();
        writeMeshFile(mesh, file);
        const TriangleMesh back = readMeshFile(file);  // refuses an open surface
        EXPECT_EQ(back.triangles.size(), mesh.triangles.size());
        EXPECT_EQ(back.vertices.size(), mesh.vertices.size());
        EXPECT_NEAR(signedVolume(back), signedVolume(mesh), 1e-4 * signedVolume(mesh));
    }
    // Binary, as asked: the PLY header says so, an STL has no "solid" text header.
    std::ifstream ply(dir / "channel.ply", std::ios::binary);
    std::string header(200, '\0');
    ply.read(&header[0], 200);
    EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
    EXPECT_EQ(fs::file_size(dir / "channel.stl"), 84 + 50 * mesh.triangles.size());
    EXPECT_THROW(writeMeshFile(mesh, (dir / "channel.obj").string()), MeshError);
    EXPECT_THROW(writeMeshFile(TriangleMesh{}, (dir / "empty.stl").string()), MeshError);
    fs::remove_all(dir);
}
