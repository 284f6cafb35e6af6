// Targets from a 3D Slicer markups file and the plan back into Slicer (docs/format.md, "3D
// Slicer files"): the problem reads the markups' points and labels in its own coordinate
// system, the plan names targets by label, the replay reads the markups file independently,
// and the written curve, point list and channel parse as Slicer reads them.
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/PathResampling.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/SlicerScene.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"
#include "support/ProblemErrors.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace needleplan;
using testing_support::problemErrorOf;
using nlohmann::json;

namespace
{
    std::string dataPath(const std::string &name)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data/" + name;
    }

    /** Three markups targets about 30 mm above a template whose normal is +z (superior). */
    std::string problemText(const std::string &targets, const std::string &frame = "")
    {
        return R"({"needle": {"radius": 60, "diameter": 1.27},)" + frame + R"( "targets": )" + targets + R"(,
            "ports": {"origin": [-18.6, -54.8, -90], "u": [1, 0, 0], "v": [0, 1, 0], "spacing": [5, 5],
                      "grid": [9, 9]},
            "search": {"rotation_samples": 36}})";
    }

    std::string markups(const std::string &file, const std::string &points = "")
    {
        return R"({"markups": ")" + dataPath(file) + "\"" + (points.empty() ? "" : R"(, "points": )" + points) + "}";
    }

    json readJsonFile(const std::filesystem::path &path)
    {
        std::ifstream in(path);
        return json::parse(in);
    }

    std::filesystem::path freshDirectory(const std::string &name)
    {
        const auto dir = std::filesystem::temp_directory_path() / ("needleplan_slicer_" + name);
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        return dir;
    }
}  // namespace

TEST(SlicerTargets, ReadsPointsAndLabelsInTheProblemsFrame)
{
    // The same points written in LPS and in RAS give the same RAS targets, bit for bit.
    const Problem lps = parseProblem(problemText(markups("targets_lps.mrk.json")), "p.json");
    const Problem ras = parseProblem(problemText(markups("targets_ras.mrk.json")), "p.json");
    EXPECT_EQ(lps.targets, ras.targets);
    EXPECT_EQ(ras.targets[0], Eigen::Vector3d(12.345678901234567, -34.5, -56.25));
    EXPECT_EQ(ras.targetLabels, std::vector<std::string>({"T1", "T2", "lesion-3"}));
    // A problem in LPS keeps the LPS file's numbers as they are.
    const Problem inLps =
        parseProblem(problemText(markups("targets_lps.mrk.json"), R"( "frame": "LPS",)"), "p.json");
    EXPECT_EQ(inLps.targets[0], Eigen::Vector3d(-12.345678901234567, 34.5, -56.25));
    // A selection by label and by number from 1, in the selection's order.
    const Problem picked = parseProblem(problemText(markups("targets_ras.mrk.json", R"(["lesion-3", 1])")), "p.json");
    EXPECT_EQ(picked.targetLabels, std::vector<std::string>({"lesion-3", "T1"}));
    EXPECT_EQ(picked.targets[1], ras.targets[0]);
}

TEST(SlicerTargets, BadMarkupsNameTheField)
{
    EXPECT_EQ(problemErrorOf(problemText(markups("targets_ras.mrk.json", R"(["T9"])"))).substr(0, 53),
              "p.json: field 'targets.points[0]': unknown label \"T9\"");
    EXPECT_NE(problemErrorOf(problemText(markups("no_such.mrk.json"))).find("field 'targets.markups': markups file '"),
              std::string::npos);
    EXPECT_EQ(problemErrorOf(problemText(markups("targets_ras.mrk.json"), R"( "frame": "XYZ",)")),
              "p.json: field 'frame': must be \"RAS\" or \"LPS\", not \"XYZ\"");
    EXPECT_EQ(problemErrorOf(problemText(R"({"markups": "x.mrk.json", "labels": []})")),
              "p.json: unknown field 'targets.labels'");
    EXPECT_NE(problemErrorOf(problemText(markups("targets_ras.mrk.json", "[4]"))).find("field 'targets.points[0]'"),
              std::string::npos);
}

TEST(SlicerScene, WritesACurveThroughEveryTargetAPointListAndAClosedChannel)
{
    const std::filesystem::path dir = freshDirectory("scene");
    const std::string problemFile = (dir / "problem.json").string();
    std::ofstream(problemFile) << problemText(markups("targets_lps.mrk.json"));
    const Problem problem = readProblemFile(problemFile);
    const Plan plan = solveProblem(problem).plan;
    ASSERT_TRUE(plan.feasible) << plan.reason;
    EXPECT_EQ(plan.targetLabels, problem.targetLabels);
    const replay::Report report = testing_support::replayLibraryPlan(plan, replay::worldFromProblemFile(problemFile));
    ASSERT_TRUE(report.ok) << report.summary();

    writeSlicerScene(problem, plan, dir.string());
    const json curve = readJsonFile(dir / slicer_files::kPath);
    EXPECT_NE(curve.at("@schema").get<std::string>().find("markups-schema-v1.0.3.json"), std::string::npos);
    const json &path = curve.at("markups").at(0);
    EXPECT_EQ(path.at("type"), "Curve");
    EXPECT_EQ(path.at("coordinateSystem"), "RAS");
    const json &controls = path.at("controlPoints");
    ASSERT_EQ(controls.size(), slicerPathPoints(plan).size());
    std::vector<Eigen::Vector3d> points;
    for (const json &c : controls)
    {
        EXPECT_EQ(c.at("positionStatus"), "defined");
        points.emplace_back(c.at("position").at(0), c.at("position").at(1), c.at("position").at(2));
    }
    const double spacing = drawnPathSpacing(plan.radius, plan.tissueDamage + plan.retractionLength);
    for (std::size_t k = 1; k < points.size(); ++k)
        EXPECT_LE((points[k] - points[k - 1]).norm(), spacing * (1.0 + 1e-12)) << k;
    EXPECT_LT((points.front() - plan.port).norm(), 1e-12);
    for (const Eigen::Vector3d &target : problem.targets)
    {
        double nearest = INFINITY;
        for (const Eigen::Vector3d &p : points)
            nearest = std::min(nearest, (p - target).norm());
        EXPECT_LT(nearest, 1e-6);
    }

    const json list = readJsonFile(dir / slicer_files::kPoints).at("markups").at(0);
    EXPECT_EQ(list.at("type"), "Fiducial");
    ASSERT_EQ(list.at("controlPoints").size(), 1 + problem.targets.size());
    EXPECT_EQ(list.at("controlPoints").at(0).at("label"), "port");
    EXPECT_EQ(list.at("controlPoints").at(3).at("label"), "lesion-3");

    // The channel: closed, as wide as the needle, around every insertion.
    const TriangleMesh channel = readMeshFile((dir / slicer_files::kChannel).string());
    EXPECT_EQ(channel.openEdges(), 0u);
    EXPECT_EQ(channelCentreLines(plan).size(), problem.targets.size());
    EXPECT_DOUBLE_EQ(channelTubeRadius(problem), 0.635);
}

TEST(SlicerScene, AnObstaclesFileNameStaysShortAndSafeWhateverItsName)
{
    EXPECT_EQ(slicer_files::obstacleFile(2, "prostate gland"), "obstacle_2_prostate_gland.ply");
    EXPECT_EQ(slicer_files::obstacleFile(1, ""), "obstacle_1.ply");
    // A 300-character name would pass the 255 bytes a file name may have.
    const std::string file = slicer_files::obstacleFile(3, std::string(300, 'n'));
    EXPECT_EQ(file, "obstacle_3_" + std::string(64, 'n') + ".ply");
    EXPECT_LE(file.size(), 255u);
}
