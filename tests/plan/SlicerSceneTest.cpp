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

    /** A problem of problemText(\e targets) written as a file in \e dir, read back and solved;
        its plan (which must exist) replayed against the file independently. */
    struct PlannedFile
    {
        std::string file;
        Problem problem;
        Plan plan;
        bool replayed{false};
    };

    PlannedFile plannedAndReplayed(const std::filesystem::path &dir, const std::string &targets)
    {
        PlannedFile planned;
        planned.file = (dir / "problem.json").string();
        std::ofstream(planned.file) << problemText(targets);
        planned.problem = readProblemFile(planned.file);
        planned.plan = solveProblem(planned.problem).plan;
        EXPECT_TRUE(planned.plan.feasible) << planned.plan.reason;
        if (!planned.plan.feasible)
            return planned;
        const replay::Report report =
            testing_support::replayLibraryPlan(planned.plan, replay::worldFromProblemFile(planned.file));
        EXPECT_TRUE(report.ok) << report.summary();
        planned.replayed = report.ok;
        return planned;
    }
}  // namespace

/** The three targets of the LPS markups file, planned and the plan replayed, with a fresh
    directory for the scene. */
class SlicerSceneOfMarkupsTargets : public ::testing::Test
{
protected:
    void SetUp() override
    {
        dir_ = freshDirectory(::testing::UnitTest::GetInstance()->current_test_info()->name());
        planned_ = plannedAndReplayed(dir_, markups("targets_lps.mrk.json"));
        ASSERT_TRUE(planned_.replayed);
    }

    std::filesystem::path dir_;
    PlannedFile planned_;
};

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

TEST_F(SlicerSceneOfMarkupsTargets, WritesACurveThroughEveryTargetAPointListAndAClosedChannel)
{
    const std::filesystem::path &dir = dir_;
    const Problem &problem = planned_.problem;
    const Plan &plan = planned_.plan;
    EXPECT_EQ(plan.targetLabels, problem.targetLabels);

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

TEST(SlicerScene, NamesItsMarkupsAndKeepsThePortsLabelApartFromATargets)
{
    // A target may be called "port": the point list's labels must stay unique.
    const std::string text = R"({"needle": {"radius": 1.5}, "targets": [[0.3, 0.65, 1.5], [0.4, 0.3, 1.4]],
        "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [3, 3]}, "search": {"rotation_samples": 36}})";
    Problem problem = parseProblem(text, "p.json");
    problem.targetLabels = {"port", "port (entry)"};
    const Plan plan = solveProblem(problem).plan;
    ASSERT_TRUE(plan.feasible) << plan.reason;
    const std::filesystem::path dir = freshDirectory("labels");
    writeSlicerScene(problem, plan, dir.string());
    const json list = readJsonFile(dir / slicer_files::kPoints).at("markups").at(0);
    EXPECT_EQ(list.at("name"), "port and targets");
    std::vector<std::string> labels;
    for (const json &c : list.at("controlPoints"))
        labels.push_back(c.at("label"));
    EXPECT_EQ(labels, std::vector<std::string>({"port (entry 2)", "port", "port (entry)"}));
    EXPECT_EQ(readJsonFile(dir / slicer_files::kPath).at("markups").at(0).at("name"), "needle path");
    // The meshes say which frame they are in, so Slicer does not take them for LPS.
    EXPECT_EQ(meshFileCoordinateSystem((dir / slicer_files::kChannel).string()), CoordinateSystem::RAS);
    std::filesystem::remove_all(dir);
}

TEST(SlicerScene, APlanAvoidsAnOrganSavedBySlicerInLpsWhereSlicerShowsIt)
{
    // Example 1's targets; a cube 0.1 wide on the middle of the unobstructed plan's first
    // insertion, saved as Slicer saves models: in LPS, tagged SPACE=LPS. The problem is in RAS.
    const std::string base = R"({"needle": {"radius": 1.5, "diameter": 0.01},
        "targets": [[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.1, 0.5, 1.6]],
        "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [5, 5]}, "search": {"rotation_samples": 61})";
    const Plan free = solveProblem(parseProblem(base + "}", "p.json")).plan;
    ASSERT_TRUE(free.feasible) << free.reason;
    const std::vector<Eigen::Vector3d> first = channelCentreLines(free).front();
    const Eigen::Vector3d centre = first[first.size() / 2];
    const std::filesystem::path dir = freshDirectory("lps_organ");
    std::ofstream obj(dir / "organ.obj");
    obj << "# 3D Slicer output. SPACE=LPS\n";
    for (int corner = 0; corner < 8; ++corner)
    {
        const Eigen::Vector3d ras =
            centre + 0.05 * Eigen::Vector3d(corner & 4 ? 1 : -1, corner & 2 ? 1 : -1, corner & 1 ? 1 : -1);
        obj << "v " << -ras.x() << " " << -ras.y() << " " << ras.z() << "\n";  // LPS
    }
    obj << "f 1 3 7\nf 1 7 5\nf 2 6 8\nf 2 8 4\nf 1 5 6\nf 1 6 2\nf 3 4 8\nf 3 8 7\nf 1 2 4\nf 1 4 3\n"
           "f 5 7 8\nf 5 8 6\n";
    obj.close();
    const std::string problemFile = (dir / "problem.json").string();
    std::ofstream(problemFile) << base << R"(, "obstacles": [{"type": "mesh", "file": "organ.obj"}]})";
    const Plan plan = solveProblem(readProblemFile(problemFile)).plan;
    ASSERT_TRUE(plan.feasible) << plan.reason;
    EXPECT_GT(plan.tissueDamage, free.tissueDamage);  // the cube was in the way where it belongs
    // The replay reads the tag itself: the plan keeps clear of the cube where Slicer shows it.
    const replay::Report report = testing_support::replayLibraryPlan(plan, replay::worldFromProblemFile(problemFile));
    EXPECT_TRUE(report.ok) << report.summary();
    const replay::Report unobstructed =
        testing_support::replayLibraryPlan(free, replay::worldFromProblemFile(problemFile));
    EXPECT_FALSE(unobstructed.ok);
    std::filesystem::remove_all(dir);
}

TEST(SlicerScene, AnEarlierPlansFilesAreRemovedAndNoOthers)
{
    const std::filesystem::path dir = freshDirectory("stale");
    const std::vector<std::string> ours{"path.mrk.json", "path_1.mrk.json", "path_12.mrk.json",      "points.mrk.json",
                                        "channel.ply",   "obstacle_3.ply",  "obstacle_2_urethra.ply"};
    const std::vector<std::string> theirs{"path_.mrk.json", "path_x.mrk.json", "obstacle_.ply", "obstacle_x.ply",
                                          "points.mrk.json.bak", "scene.mrml", "channel.stl", "path_1.json",
                                          // names obstacleFile() and pathFile() never make
                                          "path_1_backup.mrk.json", "path_01.mrk.json", "path_0.mrk.json",
                                          "obstacle_0.ply", "obstacle_2_urethra.orig.ply", "obstacle_3_a b.ply",
                                          "obstacle_4_" + std::string(65, 'n') + ".ply", "obstacle_5_.ply"};
    for (const std::vector<std::string> *names : {&ours, &theirs})
        for (const std::string &name : *names)
            std::ofstream(dir / name) << "x";
    std::filesystem::create_directory(dir / "obstacle_4.ply");  // a directory is no file of ours
    clearSlicerScene(dir.string());
    for (const std::string &name : ours)
        EXPECT_FALSE(std::filesystem::exists(dir / name)) << name;
    for (const std::string &name : theirs)
        EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    EXPECT_TRUE(std::filesystem::is_directory(dir / "obstacle_4.ply"));
    EXPECT_TRUE(
        slicer_files::isSceneFile(slicer_files::obstacleFile(7, "Harnröhre (urethra) " + std::string(70, 'x'))));
    // A problem's own file of such a name is not removed, and nothing else is either.
    std::ofstream(dir / "obstacle_1.ply") << "the problem's mesh";
    std::ofstream(dir / "path_2.mrk.json") << "an earlier plan's";
    EXPECT_THROW(clearSlicerScene(dir.string(), {(dir / "p.json").string(), (dir / "obstacle_1.ply").string()}),
                 std::runtime_error);
    EXPECT_TRUE(std::filesystem::exists(dir / "obstacle_1.ply"));
    EXPECT_TRUE(std::filesystem::exists(dir / "path_2.mrk.json"));
    std::filesystem::remove_all(dir);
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

TEST(SlicerScene, TargetsWithoutLabelsAreNamedByTheirNumberFromOne)
{
    // docs/format.md ("3D Slicer files"): the point list holds the port, then every target in
    // the problem's numbering, named as the plan names it; targets typed in the problem have no
    // labels, so they are "target 1", "target 2", ... as the plan's order counts them.
    const std::filesystem::path dir = freshDirectory("unlabelled");
    const PlannedFile planned = plannedAndReplayed(
        dir, "[[12.345678901234567, -34.5, -56.25], [-8.125, -40.03125, -61.7], [0.0, -29.875, -58.125]]");
    ASSERT_TRUE(planned.replayed);
    const Problem &problem = planned.problem;
    const Plan &plan = planned.plan;
    ASSERT_TRUE(problem.targetLabels.empty());

    writeSlicerScene(problem, plan, dir.string());
    const json list = readJsonFile(dir / slicer_files::kPoints).at("markups").at(0);
    const json &controls = list.at("controlPoints");
    ASSERT_EQ(controls.size(), 1 + problem.targets.size());
    EXPECT_EQ(controls.at(0).at("label"), "port");
    for (std::size_t i = 0; i < problem.targets.size(); ++i)
    {
        EXPECT_EQ(controls.at(i + 1).at("label"), "target " + std::to_string(i + 1));
        const json &p = controls.at(i + 1).at("position");
        EXPECT_EQ(Eigen::Vector3d(p.at(0), p.at(1), p.at(2)), problem.targets[i]) << i;
    }
}

TEST_F(SlicerSceneOfMarkupsTargets, EachChannelRunsTheWholeInsertionFromWhereItStarts)
{
    // The channel is the tissue the needle cuts: each of its centre lines starts where its
    // insertion starts (the first at the port) and is as long as that insertion, to the chords'
    // shortfall (1 mm chords on R = 60 mm arcs lose about 1e-5 of the length).
    const Problem &problem = planned_.problem;
    const Plan &plan = planned_.plan;

    // The length of each insertion: each run of insert steps.
    std::vector<double> insertions;
    bool inserting = false;
    for (const PlanStep &s : plan.steps)
    {
        const bool insert = s.action == PlanStep::Action::Insert;
        if (insert && !inserting)
            insertions.push_back(0.0);
        if (insert)
            insertions.back() += s.value;
        inserting = insert;
    }
    const std::vector<std::vector<Eigen::Vector3d>> lines = channelCentreLines(plan);
    ASSERT_EQ(lines.size(), insertions.size());
    ASSERT_FALSE(lines.empty());
    EXPECT_LT((lines.front().front() - plan.port).norm(), 1e-12);
    for (std::size_t k = 0; k < lines.size(); ++k)
    {
        double length = 0.0;
        for (std::size_t i = 1; i < lines[k].size(); ++i)
            length += (lines[k][i] - lines[k][i - 1]).norm();
        EXPECT_LE(length, insertions[k] * (1.0 + 1e-12)) << k;
        EXPECT_GE(length, insertions[k] * (1.0 - 1e-4)) << k;
    }

    // The written tube reaches back to the port: its first end cap is centred on it.
    writeSlicerScene(problem, plan, dir_.string());
    const TriangleMesh channel = readMeshFile((dir_ / slicer_files::kChannel).string());
    double nearest = INFINITY;
    for (const Eigen::Vector3d &v : channel.vertices)
        nearest = std::min(nearest, (v - plan.port).norm());
    EXPECT_LT(nearest, 1e-4);  // the file's vertices are single precision
}
