// Bad input through the library API (not the problem file): each call either throws a clear
// exception naming what is wrong, or returns a clean "no" (an infeasible plan, a refused
// motion, an OMPL error status); none crashes, hangs or produces a NaN.
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/PortSweep.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "needleplan/validity/FclArcValidator.h"
#include "support/OmplSetup.h"

#include <gtest/gtest.h>

#include <ompl/base/goals/GoalRegion.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

using namespace needleplan;
namespace ob = ompl::base;

namespace
{
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    constexpr double kInf = std::numeric_limits<double>::infinity();

    struct ThrowingCase
    {
        const char *name;
        std::function<void()> call;
        const char *mentions;  // the message names this
    };

    class ThrowsNamingTheCause : public ::testing::TestWithParam<ThrowingCase>
    {
    };

    Problem smallProblem()
    {
        Problem p;
        p.radius = 1.5;
        p.targets = {{0.3, 0.65, 1.5}, {0.4, 0.3, 1.4}};
        p.ports = PortGrid{0.4, 0.6, 0.3, 0.5, 0.0, 3, 3};
        p.rotationSamples = 12;
        return p;
    }

    Problem with(const std::function<void(Problem &)> &change)
    {
        Problem p = smallProblem();
        change(p);
        return p;
    }

    std::shared_ptr<ObstacleEnvironment> emptyWorld()
    {
        return std::make_shared<ObstacleEnvironment>(std::vector<Sphere>{}, std::vector<AlignedBox>{},
                                                     std::vector<TriangleMesh>{});
    }

    ob::SpaceInformationPtr needleSi()
    {
        auto si = std::make_shared<ob::SpaceInformation>(
            testing_support::needleSpace(1.5, false, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 2)));
        si->setup();
        return si;
    }

    std::string scratchFile(const std::string &name, const std::string &content)
    {
        const auto path = std::filesystem::temp_directory_path() / ("needleplan-api-" + name);
        std::ofstream(path) << content;
        return path.string();
    }
}  // namespace

TEST_P(ThrowsNamingTheCause, OneLine)
{
    const ThrowingCase &c = GetParam();
    try
    {
        c.call();
        ADD_FAILURE() << c.name << ": no exception";
    }
    catch (const std::exception &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find(c.mentions), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

INSTANTIATE_TEST_SUITE_P(
    LibraryApi, ThrowsNamingTheCause,
    ::testing::Values(
        ThrowingCase{"SolveNaNRadius", [] { solveProblem(with([](Problem &p) { p.radius = kNaN; })); }, "needle.radius"},
        ThrowingCase{"SolveNegativeRadius", [] { solveProblem(with([](Problem &p) { p.radius = -1; })); }, "needle.radius"},
        ThrowingCase{"SolveInfiniteRadius", [] { solveProblem(with([](Problem &p) { p.radius = kInf; })); }, "needle.radius"},
        ThrowingCase{"SolveNoTargets", [] { solveProblem(with([](Problem &p) { p.targets.clear(); })); }, "targets"},
        ThrowingCase{"SolveSeventeenTargets",
                     [] { solveProblem(with([](Problem &p) { p.targets.assign(17, Eigen::Vector3d(0.5, 0.5, 1)); })); },
                     "targets"},
        ThrowingCase{"SolveCoincidentTargets",
                     [] { solveProblem(with([](Problem &p) { p.targets[1] = p.targets[0]; })); }, "targets[1]"},
        ThrowingCase{"SolveNineTargetsExhaustively",
                     [] {
                         solveProblem(with([](Problem &p) {
                             for (int k = 0; k < 7; ++k)  // nine in all
                                 p.targets.emplace_back(0.1 * k + 0.2, 0.5, 1.0);
                             p.orderSearch = OrderSearch::Exhaustive;
                         }));
                     },
                     "search.order_search"},
        ThrowingCase{"SolveZeroBeamWidth", [] { solveProblem(with([](Problem &p) { p.beamWidth = 0; })); },
                     "search.beam_width"},
        ThrowingCase{"SolveNaNTarget",
                     [] { solveProblem(with([](Problem &p) { p.targets[1] = Eigen::Vector3d(kNaN, 0, 1); })); },
                     "targets[1]"},
        ThrowingCase{"SolveEmptyGrid", [] { solveProblem(with([](Problem &p) { p.ports.nx = 0; })); }, "ports"},
        ThrowingCase{"SolveInvertedPortRange", [] { solveProblem(with([](Problem &p) { p.ports.xMin = 2; })); }, "ports"},
        ThrowingCase{"SolveNaNSkin", [] { solveProblem(with([](Problem &p) { p.ports.z = kNaN; })); }, "ports"},
        ThrowingCase{"SolveZeroRotations", [] { solveProblem(with([](Problem &p) { p.rotationSamples = 0; })); },
                     "search.rotation_samples"},
        ThrowingCase{"SolveNegativeDiameter", [] { solveProblem(with([](Problem &p) { p.needleDiameter = -0.1; })); },
                     "needle.diameter"},
        ThrowingCase{"SolveDiameterAboveRadius", [] { solveProblem(with([](Problem &p) { p.needleDiameter = 2.0; })); },
                     "needle.diameter"},
        ThrowingCase{"SolveNaNTolerance", [] { solveProblem(with([](Problem &p) { p.collisionTolerance = kNaN; })); },
                     "search.collision_tolerance"},
        ThrowingCase{"SolveZeroRadiusSphere",
                     [] { solveProblem(with([](Problem &p) { p.spheres.push_back({Eigen::Vector3d(0, 0, 1), 0.0}); })); },
                     "spheres[0]"},
        ThrowingCase{"SolveNaNSphere",
                     [] { solveProblem(with([](Problem &p) { p.spheres.push_back({Eigen::Vector3d(kNaN, 0, 1), 0.1}); })); },
                     "spheres[0]"},
        ThrowingCase{"SolveInvertedBox",
                     [] {
                         solveProblem(with([](Problem &p) { p.boxes.push_back({Eigen::Vector3d(1, 1, 1), Eigen::Vector3d::Zero()}); }));
                     },
                     "boxes[0]"},
        ThrowingCase{"SolveInfiniteTissue",
                     [] {
                         solveProblem(with([](Problem &p) { p.tissue = AlignedBox{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kInf)}; }));
                     },
                     "tissue"},
        ThrowingCase{"ParseEmptyText", [] { parseProblem(""); }, "malformed JSON"},
        ThrowingCase{"ParseWhitespace", [] { parseProblem("   \n\t "); }, "malformed JSON"},
        ThrowingCase{"ParseNull", [] { parseProblem("null"); }, "must be an object"},
        ThrowingCase{"ParseBinaryGarbage", [] { parseProblem(std::string("\x00\xff\xfe{", 4)); }, "malformed JSON"},
        ThrowingCase{"ParseDeepNesting", [] { parseProblem(std::string(100000, '[') + std::string(100000, ']')); },
                     "must be an object"},
        ThrowingCase{"ParseMissingMeshDirectory",
                     [] {
                         parseProblem(R"({"needle": {"radius": 1.5}, "targets": [[0.5, 0.5, 1]],
                             "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [2, 2]}, "search": {"rotation_samples": 4},
                             "obstacles": [{"type": "mesh", "file": "organ.obj"}]})",
                                      "api", "/nonexistent/dir");
                     },
                     "obstacles[0].file"},
        ThrowingCase{"MeshIsADirectory", [] { readMeshFile(std::filesystem::temp_directory_path().string()); },
                     "is not a file"},
        ThrowingCase{"MeshEmptyFile", [] { readMeshFile(scratchFile("empty.obj", "")); }, "empty.obj"},
        ThrowingCase{"MeshFaceIndexOutOfRange",
                     [] { readMeshFile(scratchFile("bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")); },
                     "bad-index.obj"},
        ThrowingCase{"MeshSingleTriangle",
                     [] { readMeshFile(scratchFile("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")); },
                     "not a closed surface"},
        ThrowingCase{"MeshNaNVertex",
                     [] { readMeshFile(scratchFile("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n")); },
                     "nan.obj"},
        ThrowingCase{"StateSpaceZeroRadius", [] { NeedleStateSpace space(0.0); }, "radius"},
        ThrowingCase{"StateSpaceNaNRadius", [] { NeedleStateSpace space(kNaN); }, "radius"},
        ThrowingCase{"StateSpaceInfiniteRadius", [] { NeedleStateSpace space(kInf); }, "radius"},
        ThrowingCase{"GoalWithoutTargets", [] { MultiTargetGoal goal(needleSi(), {}, 0.0); }, "at least one target"},
        ThrowingCase{"GoalNaNTarget", [] { MultiTargetGoal goal(needleSi(), {{kNaN, 0, 1}}, 0.0); }, "finite"},
        ThrowingCase{"GoalNegativeTolerance", [] { MultiTargetGoal goal(needleSi(), {{0.5, 0.5, 1}}, -1.0); }, "tolerance"},
        ThrowingCase{"GoalNaNTolerance", [] { MultiTargetGoal goal(needleSi(), {{0.5, 0.5, 1}}, kNaN); }, "tolerance"},
        ThrowingCase{"FclNoEnvironment", [] { FclArcValidator v(nullptr, 0.0, 1e-3); }, "environment"},
        ThrowingCase{"FclNegativeNeedle", [] { FclArcValidator v(emptyWorld(), -1.0, 1e-3); }, "needle radius"},
        ThrowingCase{"FclNaNNeedle", [] { FclArcValidator v(emptyWorld(), kNaN, 1e-3); }, "needle radius"},
        ThrowingCase{"FclZeroTolerance", [] { FclArcValidator v(emptyWorld(), 0.0, 0.0); }, "tolerance"},
        ThrowingCase{"FclInfiniteTolerance", [] { FclArcValidator v(emptyWorld(), 0.0, kInf); }, "tolerance"},
        ThrowingCase{"SearchWithoutTargets", [] { MultiTargetSearch s(1.5, {}, nullptr, {}); }, "targets"},
        ThrowingCase{"SearchNaNRadius", [] { MultiTargetSearch s(kNaN, {{0.5, 0.5, 1}}, nullptr, {}); }, "radius"},
        ThrowingCase{"SearchZeroRotations",
                     [] {
                         SearchSettings settings;
                         settings.rotationSamples = 0;
                         MultiTargetSearch s(1.5, {{0.5, 0.5, 1}}, nullptr, settings);
                     },
                     "rotation"}),
    [](const ::testing::TestParamInfo<ThrowingCase> &info) { return std::string(info.param.name); });

// Coincident targets are bad input (SolveCoincidentTargets above); collinear ones are a problem.
TEST(LibraryApi, CollinearTargetsGiveACleanAnswer)
{
    for (const auto &targets : std::vector<std::vector<Eigen::Vector3d>>{
             {{0.5, 0.4, 0.6}, {0.5, 0.4, 1.0}, {0.5, 0.4, 1.4}}})  // on one vertical line
    {
        const Problem problem = with([&](Problem &p) { p.targets = targets; });
        const Solution solution = solveProblem(problem);
        const std::string json = planToJson(solution.plan);
        EXPECT_EQ(json.find("null"), std::string::npos) << json;
        if (!solution.plan.feasible)
            EXPECT_FALSE(solution.plan.reason.empty());
    }
}

TEST(LibraryApi, AnEmptyPortSweepIsCompleteAndHoldsNoPlan)
{
    const MultiTargetSearch search(1.5, {{0.5, 0.5, 1.0}}, nullptr, {});
    PortSweep sweep(search, {});
    EXPECT_TRUE(sweep.advance(2));
    EXPECT_FALSE(sweep.bestPort().has_value());
}

TEST(LibraryApi, ThePlannerRefusesWhatItCannotUseWithAnOmplStatus)
{
    testing_support::quietOmpl();
    const ob::SpaceInformationPtr si = needleSi();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    MultiTargetInsertionPlanner planner(si);
    planner.setProblemDefinition(pdef);
    EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::INVALID_GOAL);  // no goal at all
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>{{0.5, 0.5, 1}}, 0.0));
    EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::INVALID_START);  // no port region, no start states
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>(8, Eigen::Vector3d(0.5, 0.5, 1)), 0.0));
    planner.clear();
    EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::INVALID_GOAL);  // eight targets
}
