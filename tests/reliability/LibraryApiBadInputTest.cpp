// Bad input through the library API (not the problem file): each call either throws a clear
// exception naming what is wrong, or returns a clean "no" (an infeasible plan, a refused
// motion, an OMPL error status); none crashes, hangs or produces a NaN.
#include "needleplan/Limits.h"
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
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
#include <sstream>
#include <utility>
#include <vector>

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
        ThrowingCase{"SolveNaNRadius", [] { solveProblem(with([](Problem &p) { p.radius = kNaN; })); },
                     "needle.radius"},
        ThrowingCase{"SolveNegativeRadius", [] { solveProblem(with([](Problem &p) { p.radius = -1; })); },
                     "needle.radius"},
        ThrowingCase{"SolveInfiniteRadius", [] { solveProblem(with([](Problem &p) { p.radius = kInf; })); },
                     "needle.radius"},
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
        ThrowingCase{"SolveInvertedPortRange", [] { solveProblem(with([](Problem &p) { p.ports.xMin = 2; })); },
                     "ports"},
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
                     [] {
                         solveProblem(with([](Problem &p) { p.spheres.push_back({Eigen::Vector3d(0, 0, 1), 0.0}); }));
                     },
                     "spheres[0]"},
        ThrowingCase{
            "SolveNaNSphere",
            [] { solveProblem(with([](Problem &p) {
                     p.spheres.push_back({Eigen::Vector3d(kNaN, 0, 1), 0.1});
                 })); },
            "spheres[0]"},
        ThrowingCase{"SolveInvertedBox",
                     [] {
                         solveProblem(with([](Problem &p) {
                             p.boxes.push_back({Eigen::Vector3d(1, 1, 1), Eigen::Vector3d::Zero()});
                         }));
                     },
                     "boxes[0]"},
        ThrowingCase{"SolveInfiniteTissue",
                     [] {
                         solveProblem(with([](Problem &p) {
                             p.tissue = AlignedBox{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kInf)};
                         }));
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
        ThrowingCase{"MeshEmptyFile", [] { readMeshFile(scratchFile("empty.obj", "")); }, "empty.obj': is empty"},
        ThrowingCase{"MeshEmptyGlb", [] { readMeshFile(scratchFile("empty.glb", "")); }, "empty.glb': is empty"},
        ThrowingCase{"MeshFaceIndexOutOfRange",
                     [] { readMeshFile(scratchFile("bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")); },
                     "bad-index.obj"},
        ThrowingCase{"MeshSingleTriangle",
                     [] { readMeshFile(scratchFile("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")); },
                     "not a closed surface"},
        ThrowingCase{"MeshNaNVertex",
                     [] {
                         readMeshFile(scratchFile(
                             "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"));
                     },
                     "nan.obj"},
        ThrowingCase{"StateSpaceZeroRadius", [] { NeedleStateSpace space(0.0); }, "radius"},
        ThrowingCase{"StateSpaceNaNRadius", [] { NeedleStateSpace space(kNaN); }, "radius"},
        ThrowingCase{"StateSpaceInfiniteRadius", [] { NeedleStateSpace space(kInf); }, "radius"},
        ThrowingCase{"GoalWithoutTargets", [] { MultiTargetGoal goal(needleSi(), {}, 0.0); }, "at least one target"},
        ThrowingCase{"GoalNaNTarget",
                     [] {
                         MultiTargetGoal goal(needleSi(), {{kNaN, 0, 1}}, 0.0);
                     },
                     "finite"},
        ThrowingCase{"GoalNegativeTolerance",
                     [] {
                         MultiTargetGoal goal(needleSi(), {{0.5, 0.5, 1}}, -1.0);
                     },
                     "tolerance"},
        ThrowingCase{"GoalNaNTolerance",
                     [] {
                         MultiTargetGoal goal(needleSi(), {{0.5, 0.5, 1}}, kNaN);
                     },
                     "tolerance"},
        ThrowingCase{"FclNoEnvironment", [] { FclArcValidator v(nullptr, 0.0, 1e-3); }, "environment"},
        ThrowingCase{"FclNegativeNeedle", [] { FclArcValidator v(emptyWorld(), -1.0, 1e-3); }, "needle radius"},
        ThrowingCase{"FclNaNNeedle", [] { FclArcValidator v(emptyWorld(), kNaN, 1e-3); }, "needle radius"},
        ThrowingCase{"FclZeroTolerance", [] { FclArcValidator v(emptyWorld(), 0.0, 0.0); }, "tolerance"},
        ThrowingCase{"FclInfiniteTolerance", [] { FclArcValidator v(emptyWorld(), 0.0, kInf); }, "tolerance"},
        ThrowingCase{"SearchWithoutTargets", [] { MultiTargetSearch s(1.5, {}, nullptr, {}); }, "targets"},
        ThrowingCase{"SearchNaNRadius",
                     [] {
                         MultiTargetSearch s(kNaN, {{0.5, 0.5, 1}}, nullptr, {});
                     },
                     "radius"},
        ThrowingCase{"SearchZeroRotations",
                     [] {
                         SearchSettings settings;
                         settings.rotationSamples = 0;
                         MultiTargetSearch s(1.5, {{0.5, 0.5, 1}}, nullptr, settings);
                     },
                     "rotation"}),
    [](const ::testing::TestParamInfo<ThrowingCase> &info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// The CLI's bad-input battery (tests/cli/CliTest.cpp), through the library API: every case about
// a problem's content, not its JSON, is also built in code, from the same valid problem, and
// checkProblem, solveProblem and applyProblem refuse it with the ProblemError the reader raises
// for the file: the one validation (validateProblem) behind all of them.
// ---------------------------------------------------------------------------------------------
namespace
{
    /** The CLI battery's problem text: members (key, raw JSON), starting from its valid problem. */
    class ProblemText
    {
    public:
        ProblemText &set(const std::string &key, const std::string &rawValue)
        {
            for (auto &m : members_)
                if (m.first == key)
                {
                    m.second = rawValue;
                    return *this;
                }
            members_.emplace_back(key, rawValue);
            return *this;
        }

        std::string str() const
        {
            std::string text = "{\n";
            for (std::size_t i = 0; i < members_.size(); ++i)
                text +=
                    "  \"" + members_[i].first + "\": " + members_[i].second + (i + 1 < members_.size() ? ",\n" : "\n");
            return text + "}\n";
        }

    private:
        std::vector<std::pair<std::string, std::string>> members_{
            {"needle", R"({"radius": 1.5})"},
            {"targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.1, 0.5, 1.6]])"},
            {"ports", R"({"x": [0.0, 1.0], "y": [0.0, 1.0], "z": 0.0, "grid": [5, 5]})"},
            {"search", R"({"rotation_samples": 36})"}};
    };

    ProblemText fileWith(const std::string &key, const std::string &rawValue)
    {
        return ProblemText().set(key, rawValue);
    }

    struct ContentCase
    {
        std::string name;                     // the CLI battery's case
        std::string file;                     // its problem text
        std::function<void(Problem &)> code;  // the same change to the valid problem, in code
        std::string expect;                   // what the CLI battery expects the message to contain
        /** The code's message is the file's, with this obstacle field ("obstacles[0]") named as a
            problem built in code names it (second: "spheres[0]"); empty: the same message. */
        std::pair<std::string, std::string> rename{};
        /** False where the file's message is about the file itself (a JSON number overflowing, a
            mesh file): then both only name the field. */
        bool sameMessage{true};

        friend void PrintTo(const ContentCase &c, std::ostream *os)
        {
            *os << c.name;
        }
    };

    const char *const kTissueText = R"({"min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 2.0]})";
    const AlignedBox kTissueBox{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 2)};
    const char *const kNineTargets =
        R"([[0.10, 0.20, 1.00], [0.15, 0.24, 1.03], [0.20, 0.28, 1.06], [0.25, 0.32, 1.09], [0.30, 0.36, 1.12], [0.35, 0.40, 1.15], [0.40, 0.44, 1.18], [0.45, 0.48, 1.21], [0.50, 0.52, 1.24]])";

    /** The first \e n targets of the CLI battery's line of targets (0.10, 0.20, 1.00) + k (0.05, 0.04, 0.03). */
    std::vector<Eigen::Vector3d> lineOfTargets(int n)
    {
        std::vector<Eigen::Vector3d> targets;
        for (int k = 0; k < n; ++k)
            targets.emplace_back(0.10 + 0.05 * k, 0.20 + 0.04 * k, 1.00 + 0.03 * k);
        return targets;
    }

    std::string lineOfTargetsText(int n)
    {
        std::string text = "[";
        for (const Eigen::Vector3d &t : lineOfTargets(n))
        {
            std::ostringstream point;
            point.precision(17);
            point << "[" << t.x() << ", " << t.y() << ", " << t.z() << "]";
            text += (text.size() > 1 ? ", " : "") + point.str();
        }
        return text + "]";
    }

    std::string meshPath(const std::string &name)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/data/" + name;
    }

    /** The CLI battery's content cases. Left out, because a Problem in code cannot hold what
        the file got wrong: RotationSamplesNegative and IntermediateTurnsNegative (unsigned
        members), IntermediateDepthsEmpty and ZeroCollisionTolerance (in a Problem, no depths and
        a tolerance of 0 mean the defaults), the order search's name (an enum), and the cases
        about the JSON itself (syntax, types, missing, unknown and repeated keys, mesh files). */
    std::vector<ContentCase> contentCases()
    {
        const std::string tissue = kTissueText;
        return {
            {"RadiusZero", fileWith("needle", R"({"radius": 0})").str(), [](Problem &p) { p.radius = 0; },
             "field 'needle.radius'"},
            {"RadiusNegative", fileWith("needle", R"({"radius": -1.5})").str(), [](Problem &p) { p.radius = -1.5; },
             "field 'needle.radius'"},
            {"RadiusOverflowsToInfinity",
             fileWith("needle", R"({"radius": 1e999})").str(),
             [](Problem &p) { p.radius = kInf; },
             "field 'needle.radius'",
             {},
             false},
            {"TargetsEmpty", fileWith("targets", "[]").str(), [](Problem &p) { p.targets.clear(); }, "field 'targets'"},
            {"CoincidentTargets", fileWith("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.3, 0.65, 1.5]])").str(),
             [](Problem &p) { p.targets[2] = p.targets[0]; }, "field 'targets[2]"},
            {"TargetOutsideTissue",
             fileWith("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 2.5]])").set("tissue", tissue).str(),
             [](Problem &p) {
                 p.targets = {{0.3, 0.65, 1.5}, {0.4, 0.3, 2.5}};
                 p.tissue = kTissueBox;
             },
             "field 'targets[1]"},
            {"TargetOnSkinPlane", fileWith("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 0.0]])").str(),
             [](Problem &p) {
                 p.targets = {{0.3, 0.65, 1.5}, {0.4, 0.3, 0.0}};
             },
             "field 'targets[1]"},
            {"TargetBelowSkin", fileWith("targets", R"([[0.3, 0.65, -0.5]])").str(),
             [](Problem &p) {
                 p.targets = {{0.3, 0.65, -0.5}};
             },
             "field 'targets[0]"},
            {"PortRangeInverted", fileWith("ports", R"({"x": [1.0, 0.0], "y": [0, 1], "z": 0, "grid": [5, 5]})").str(),
             [](Problem &p) { std::swap(p.ports.xMin, p.ports.xMax); }, "field 'ports.x'"},
            {"EmptyPortRangeWithManyPorts",
             fileWith("ports", R"({"x": [0.5, 0.5], "y": [0, 1], "z": 0, "grid": [5, 5]})").str(),
             [](Problem &p) { p.ports.xMin = p.ports.xMax = 0.5; }, "field 'ports.grid[0]'"},
            {"CountOneWithWideRange", fileWith("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [5, 1]})").str(),
             [](Problem &p) { p.ports.ny = 1; }, "field 'ports.grid[1]'"},
            {"GridCountZero", fileWith("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [0, 5]})").str(),
             [](Problem &p) { p.ports.nx = 0; }, "field 'ports.grid[0]'"},
            {"TooManyPorts", fileWith("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [1001, 1000]})").str(),
             [](Problem &p) {
                 p.ports.nx = 1001;
                 p.ports.ny = 1000;
             },
             "field 'ports.grid'"},
            {"RotationSamplesZero", fileWith("search", R"({"rotation_samples": 0})").str(),
             [](Problem &p) { p.rotationSamples = 0; }, "field 'search.rotation_samples'"},
            {"ExhaustiveNineTargets",
             fileWith("targets", kNineTargets)
                 .set("search", R"({"rotation_samples": 12, "order_search": "exhaustive"})")
                 .str(),
             [](Problem &p) {
                 p.targets = lineOfTargets(9);
                 p.rotationSamples = 12;
                 p.orderSearch = OrderSearch::Exhaustive;
             },
             "field 'search.order_search'"},
            {"BranchAndBoundElevenTargets",
             fileWith("targets", lineOfTargetsText(11))
                 .set("search", R"({"rotation_samples": 12, "order_search": "branch_and_bound"})")
                 .str(),
             [](Problem &p) {
                 p.targets = lineOfTargets(11);
                 p.rotationSamples = 12;
                 p.orderSearch = OrderSearch::BranchAndBound;
             },
             "field 'search.order_search'"},
            {"SeventeenTargets", fileWith("targets", lineOfTargetsText(17)).str(),
             [](Problem &p) { p.targets = lineOfTargets(17); }, "field 'targets'"},
            {"IntermediateTurnsTooMany",
             fileWith("search", R"({"rotation_samples": 12, "intermediate_turns": 4})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.intermediateTurns = 4;
             },
             "field 'search.intermediate_turns'"},
            {"IntermediateGridZero", fileWith("search", R"({"rotation_samples": 12, "intermediate_grid": 0})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.intermediateGrid = 0;
             },
             "field 'search.intermediate_grid'"},
            {"IntermediateRotationsZero",
             fileWith("search", R"({"rotation_samples": 12, "intermediate_rotations": 0})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.intermediateRotations = 0;
             },
             "field 'search.intermediate_rotations'"},
            {"MaxPuncturesSeventeen", fileWith("search", R"({"rotation_samples": 12, "max_punctures": 17})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.maxPunctures = 17;
             },
             "field 'search.max_punctures'"},
            {"IntermediateDepthAboveTheSkin",
             fileWith("search", R"({"rotation_samples": 12, "intermediate_depths": [0.5, -0.5]})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.intermediateDepths = {0.5, -0.5};
             },
             "field 'search.intermediate_depths[1]'"},
            {"IntermediateTurnsTooMuchWork",
             fileWith("search", R"({"rotation_samples": 12, "intermediate_turns": 3, "intermediate_grid": 50})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.intermediateTurns = 3;
                 p.intermediateGrid = 50;
             },
             "field 'search.intermediate_turns'"},
            {"BeamWidthZero", fileWith("search", R"({"rotation_samples": 12, "beam_width": 0})").str(),
             [](Problem &p) {
                 p.rotationSamples = 12;
                 p.beamWidth = 0;
             },
             "field 'search.beam_width'"},
            {"SearchTooLarge",
             fileWith("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [1000, 1000]})")
                 .set("search", R"({"rotation_samples": 1000})")
                 .str(),
             [](Problem &p) {
                 p.ports.nx = p.ports.ny = 1000;
                 p.rotationSamples = 1000;
             },
             "field 'search.rotation_samples'"},
            {"SphereNegativeRadius",
             fileWith("obstacles", R"([{"type": "sphere", "center": [0.25, 0.25, 0.25], "radius": -0.15}])").str(),
             [](Problem &p) {
                 p.spheres.push_back({Eigen::Vector3d(0.25, 0.25, 0.25), -0.15});
             },
             "field 'obstacles[0].radius'",
             {"obstacles[0]", "spheres[0]"}},
            {"TargetInsideSphere",
             fileWith("obstacles", R"([{"type": "sphere", "center": [0.4, 0.3, 1.4], "radius": 0.05}])").str(),
             [](Problem &p) {
                 p.spheres.push_back({Eigen::Vector3d(0.4, 0.3, 1.4), 0.05});
             },
             "field 'targets[1]",
             {"obstacles[0]", "spheres[0]"}},
            {"BoxMinNotBelowMax",
             fileWith("obstacles", R"([{"type": "box", "min": [0.1, 0.1, 0.3], "max": [0.2, 0.2, 0.2]}])").str(),
             [](Problem &p) {
                 p.boxes.push_back({Eigen::Vector3d(0.1, 0.1, 0.3), Eigen::Vector3d(0.2, 0.2, 0.2)});
             },
             "field 'obstacles[0]'",
             {"obstacles[0]", "boxes[0]"}},
            {"BoxHoldingATarget",
             fileWith("obstacles", R"([{"type": "box", "min": [0.2, 0.2, 1.0], "max": [0.5, 0.5, 1.45]}])").str(),
             [](Problem &p) {
                 p.boxes.push_back({Eigen::Vector3d(0.2, 0.2, 1.0), Eigen::Vector3d(0.5, 0.5, 1.45)});
             },
             "field 'targets[1]",
             {"obstacles[0]", "boxes[0]"}},
            {"MeshFileOpenSurface",
             fileWith("obstacles", R"([{"type": "mesh", "file": ")" + meshPath("open_cube.obj") + R"("}])").str(),
             [](Problem &p) {
                 MeshObstacle open{"open_cube.obj", readMeshFile(meshPath("unit_cube.obj"))};
                 open.mesh.triangles.pop_back();
                 p.meshes.push_back(open);
             },
             "is not a closed surface",
             {},
             false},
            {"MeshHoldingATarget",
             fileWith("obstacles", R"([{"type": "mesh", "file": ")" + meshPath("cube_around_target2.obj") + R"("}])")
                 .str(),
             [](Problem &p) {
                 const std::string file = meshPath("cube_around_target2.obj");
                 p.meshes.push_back({file, readMeshFile(file)});
             },
             "field 'targets[1] (0.4, 0.3, 1.4)': lies inside obstacles[0]",
             {"obstacles[0]", "meshes[0]"}},
            {"NegativeNeedleDiameter", fileWith("needle", R"({"radius": 1.5, "diameter": -0.1})").str(),
             [](Problem &p) { p.needleDiameter = -0.1; }, "field 'needle.diameter'"},
            {"NegativeLimit", fileWith("limits", R"({"max_depth": -1})").str(),
             [](Problem &p) { p.limits.maxDepth = -1.0; }, "field 'limits.max_depth'"},
            {"EntryAngleAbove180", fileWith("limits", R"({"max_entry_angle_deg": 200})").str(),
             [](Problem &p) { p.limits.maxEntryAngleDeg = 200.0; }, "field 'limits.max_entry_angle_deg'"},
            {"TinyCollisionTolerance",
             fileWith("search", R"({"rotation_samples": 11, "collision_tolerance": 1e-9})").str(),
             [](Problem &p) {
                 p.rotationSamples = 11;
                 p.collisionTolerance = 1e-9;
             },
             "field 'search.collision_tolerance'"},
            {"HugeCollisionTolerance",
             fileWith("search", R"({"rotation_samples": 11, "collision_tolerance": 1})").str(),
             [](Problem &p) {
                 p.rotationSamples = 11;
                 p.collisionTolerance = 1.0;
             },
             "field 'search.collision_tolerance'"},
            {"TissueMinNotBelowMax", fileWith("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 0]})").str(),
             [](Problem &p) {
                 p.tissue = AlignedBox{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0)};
             },
             "field 'tissue'"},
            {"ReferenceOrderNotATargetNumber",
             fileWith("reference", R"({"order": [1e300, 1, 3]})").str(),
             [](Problem &p) {
                 p.reference = PublishedReference{};
                 p.reference->order = {0, 1, 3};
             },
             "field 'reference.order[0]'",
             {},
             false},
        };
    }

    /** The message \e call throws as a ProblemError, or a note that it threw none. */
    std::string problemError(const std::function<void()> &call)
    {
        try
        {
            call();
        }
        catch (const ProblemError &e)
        {
            return e.what();
        }
        catch (const std::exception &e)
        {
            return std::string("not a ProblemError: ") + e.what();
        }
        return "no error";
    }

    class ContentErrors : public ::testing::TestWithParam<ContentCase>
    {
    };
}  // namespace

TEST_P(ContentErrors, AreTheReadersThroughTheLibraryApi)
{
    const ContentCase &c = GetParam();
    const std::string origin = "api.json";
    const std::string prefix = origin + ": ";

    // The file, as the CLI reads it.
    const std::string fromFile = problemError([&] { parseProblem(c.file, origin); });
    ASSERT_EQ(fromFile.rfind(prefix, 0), 0u) << fromFile;
    EXPECT_NE(fromFile.find(c.expect), std::string::npos) << fromFile;
    std::string expected = fromFile.substr(prefix.size());
    if (!c.rename.first.empty())
    {
        const auto at = expected.find(c.rename.first);
        ASSERT_NE(at, std::string::npos) << expected;
        expected.replace(at, c.rename.first.size(), c.rename.second);
    }

    // The same change, in code, to the valid problem the file starts from.
    Problem problem = parseProblem(ProblemText().str(), origin);
    c.code(problem);
    const std::string fromCheck = problemError([&] { checkProblem(problem); });
    const std::string fromSolve = problemError([&] { solveProblem(problem); });
    testing_support::quietOmpl();
    const ob::SpaceInformationPtr si = needleSi();
    ob::ProblemDefinition pdef(si);
    MultiTargetInsertionPlanner planner(si);
    const std::string fromSetup = problemError([&] { applyProblem(problem, pdef, planner); });
    for (const std::string *message : {&fromCheck, &fromSolve, &fromSetup})
    {
        if (c.sameMessage)
            EXPECT_EQ(*message, expected) << "the file said: " << fromFile;
        else
        {
            const std::string field = c.rename.first.empty() ? c.expect : c.rename.second;
            EXPECT_EQ(message->rfind("field '", 0), 0u) << *message;
            EXPECT_NE(message->find(field), std::string::npos) << *message;
        }
        EXPECT_EQ(message->find('\n'), std::string::npos) << *message;
    }
}

INSTANTIATE_TEST_SUITE_P(CliBattery, ContentErrors, ::testing::ValuesIn(contentCases()),
                         [](const ::testing::TestParamInfo<ContentCase> &info) { return info.param.name; });

TEST(LibraryApi, AValidProblemPassesEveryEntryPointsValidation)
{
    const Problem problem = parseProblem(ProblemText().str());
    EXPECT_NO_THROW(checkProblem(problem));
    EXPECT_NO_THROW(validateProblem(problem));
    EXPECT_NO_THROW(validateTargets(problem.targets, problem.radius, OrderSearch::Exhaustive));
}

TEST(LibraryApi, TheTargetChecksForThePlannerNameTheTargets)
{
    const std::vector<Eigen::Vector3d> nine = lineOfTargets(9);
    EXPECT_EQ(problemError([&] { validateTargets(nine, 1.5, OrderSearch::Exhaustive); }),
              "field 'search.order_search': 'exhaustive' takes at most 8 targets, not 9; use \"beam\" or \"auto\"");
    EXPECT_EQ(problemError([&] { validateTargets(nine, 1.5); }), "no error");
    EXPECT_EQ(problemError([&] { validateTargets({}, 1.5); }), "field 'targets': must have 1 to 16 entries, not 0");
    EXPECT_EQ(problemError([&] { validateTargets({{0.5, 0.5, 1.0}, {0.5, 0.5, 1.0 + 1e-10}}, 1.5); }),
              "field 'targets[1] (0.5, 0.5, 1.0000000001)': coincides with targets[0]");
    EXPECT_EQ(problemError([&] { validateTargets({{0.5, 0.5, 1.0}, {0.5, 0.5, 1.0 + 1e-6}}, 1.5); }), "no error");
    EXPECT_EQ(problemError([&] {
                  validateTargets({{0.5, 0.5, 1.0}, {0.5, 2e5, 1.0}}, 1.5);
              }),
              "field 'targets[1] (0.5, 200000, 1)': lies 133333.333333 R from the origin, more than the limit of "
              "100000 R, beyond which a double's round-off is no longer well below the 1e-9 R a plan is exact to");
    EXPECT_EQ(problemError([&] { validateTargets({{0.5, 0.5, 1.0}, {0.5, 1.5e5, 1.0}}, 1.5); }), "no error");
}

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
    pdef->setGoal(
        std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>(8, Eigen::Vector3d(0.5, 0.5, 1)), 0.0));
    planner.clear();
    EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::INVALID_GOAL);  // eight targets
}

namespace
{
    /** validateProblem()'s message for \e p, or "no error". */
    std::string validationErrorOf(const Problem &p)
    {
        return problemError([&p] { validateProblem(p); });
    }
}  // namespace

TEST(LibraryApi, EachRangeOfTheValidationEndsWhereTheFormatSaysItDoes)
{
    // docs/format.md: needle.diameter is "below the radius" (the needle must still bend round
    // its own centre), so exactly the radius is refused and the double below it is not.
    EXPECT_NE(validationErrorOf(with([](Problem &p) { p.needleDiameter = p.radius; })).find("needle.diameter"),
              std::string::npos);
    EXPECT_EQ(validationErrorOf(with([](Problem &p) { p.needleDiameter = std::nextafter(p.radius, 0.0); })),
              "no error");
    // search.collision_tolerance is "a number from 1e-6 R to R/10": both ends are in the range.
    for (double times : {limit::kMinCollisionTolerance, limit::kMaxCollisionTolerance})
    {
        EXPECT_EQ(validationErrorOf(with([&](Problem &p) { p.collisionTolerance = times * p.radius; })), "no error")
            << times;
    }
    EXPECT_NE(validationErrorOf(with([](Problem &p) {
                  p.collisionTolerance = std::nextafter(limit::kMaxCollisionTolerance * p.radius, kInf);
              })).find("search.collision_tolerance"),
              std::string::npos);
    EXPECT_NE(validationErrorOf(with([](Problem &p) {
                  p.collisionTolerance = std::nextafter(limit::kMinCollisionTolerance * p.radius, 0.0);
              })).find("search.collision_tolerance"),
              std::string::npos);
    // A target whose distance from a sphere is exactly the sphere's clearance "lies within" it
    // (format.md, obstacles' clearance): the needle cannot keep that margin and reach it. Every
    // number here is exact: the target is 0.5 from the centre, 0.25 from the surface.
    auto clearedBy = [](double clearance) {
        return with([&](Problem &p) {
            p.spheres.push_back({p.targets[0] + Eigen::Vector3d(0.0, 0.0, 0.5), 0.25});
            p.sphereTraits.push_back({"", clearance});
        });
    };
    EXPECT_EQ(validationErrorOf(clearedBy(0.25)),
              "field 'targets[0] (0.3, 0.65, 1.5)': lies within 0.25 of spheres[0] (its clearance)");
    EXPECT_EQ(validationErrorOf(clearedBy(std::nextafter(0.25, 0.0))), "no error");
}
