// The benchmark pipeline's smoke run (tests/benchmark/smoke.json through scripts/benchmark.sh,
// run by CTest just before this test): the OMPL logs, the Planner Arena database, the plots and
// the summaries exist, every run carries the extra properties, and every reported answer
// replays: needleplan's plans through the independent replay, the baselines' branches state by
// state (in the tissue, clear of the sphere, each ending within the tolerance of the target it
// claims). The run has two problems, the same targets with each needle.steering: smoke_problem
// (the paper's constant curvature) and smoke_problem_bounded (bounded curvature), and every
// planner must record that it planned the problem's own model.
#include "support/Replay.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
    fs::path smokeOutput()
    {
        const char *dir = std::getenv("NEEDLEPLAN_SMOKE_OUT");
        return dir != nullptr ? fs::path(dir) : fs::path();
    }

    std::string read(const fs::path &file)
    {
        std::ifstream in(file);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }

    std::string problemFile(const std::string &problem)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/tests/benchmark/" + problem + ".json";
    }

    /** One planner's block of an OMPL benchmark log. */
    struct PlannerBlock
    {
        std::string name;
        std::map<std::string, std::string> common;           // "name = value" lines
        std::vector<std::map<std::string, std::string>> runs;  // property name -> value
        std::vector<std::string> progress;                    // progress property names
    };

    std::vector<std::string> readNames(std::istream &log, const std::string &countLine)
    {
        std::vector<std::string> names(std::stoul(countLine));
        for (std::string &name : names)
            std::getline(log, name);
        return names;
    }

    /** The planner blocks of the log of \e problem: after "N planners", per planner its name,
        its common properties, its runs and its progress properties, ending with ".". */
    std::vector<PlannerBlock> plannerBlocks(const std::string &problem)
    {
        std::istringstream log(read(smokeOutput() / "logs" / (problem + ".log")));
        std::string line;
        const auto isPlannerCount = [](const std::string &l) {
            const std::size_t space = l.find(' ');
            return space != std::string::npos && space > 0 && l.substr(space) == " planners" &&
                   std::all_of(l.begin(), l.begin() + std::ptrdiff_t(space),
                               [](char c) { return c >= '0' && c <= '9'; });
        };
        while (std::getline(log, line) && !isPlannerCount(line))
        {
        }
        std::vector<PlannerBlock> blocks;
        while (std::getline(log, line))
        {
            if (line.empty() || line == ".")
                continue;
            PlannerBlock block;
            block.name = line;
            std::getline(log, line);  // "K common properties"
            for (const std::string &setting : readNames(log, line))
            {
                const std::size_t eq = setting.find(" = ");
                if (eq != std::string::npos)
                    block.common[setting.substr(0, eq)] = setting.substr(eq + 3);
            }
            std::getline(log, line);  // "M properties for each run"
            const std::vector<std::string> names = readNames(log, line);
            std::getline(log, line);  // "R runs"
            const std::size_t runs = std::stoul(line);
            for (std::size_t r = 0; r < runs; ++r)
            {
                std::getline(log, line);
                std::map<std::string, std::string> run;
                std::istringstream values(line);
                for (const std::string &name : names)
                {
                    std::string value;
                    std::getline(values, value, ';');
                    run[name] = value.empty() || value[0] != ' ' ? value : value.substr(1);
                }
                block.runs.push_back(run);
            }
            std::getline(log, line);  // "P progress properties for each run"
            block.progress = readNames(log, line);
            std::getline(log, line);  // "R runs"
            for (std::size_t r = 0, n = std::stoul(line); r < n; ++r)
                std::getline(log, line);
            blocks.push_back(block);
        }
        return blocks;
    }

    const PlannerBlock *needleplanBlock(const std::vector<PlannerBlock> &blocks)
    {
        for (const PlannerBlock &b : blocks)
            if (b.name.find("MultiTargetInsertion") != std::string::npos)
                return &b;
        return nullptr;
    }

    /** The two problems of the smoke run and the steering each one asks for. */
    struct SmokeProblem
    {
        std::string name;
        std::string steering;
    };
    void PrintTo(const SmokeProblem &problem, std::ostream *out)
    {
        *out << problem.name;
    }
    const SmokeProblem kProblems[] = {{"smoke_problem", "constant_curvature"},
                                      {"smoke_problem_bounded", "bounded_curvature"}};

    class BenchmarkSmokeProblem : public testing::TestWithParam<SmokeProblem>
    {
    };
}  // namespace

TEST(BenchmarkSmoke, WritesTheLogsTheDatabaseThePlotsAndTheSummaries)
{
    const fs::path out = smokeOutput();
    ASSERT_FALSE(out.empty()) << "NEEDLEPLAN_SMOKE_OUT is not set";
    for (const char *file : {"logs/smoke_problem.log", "logs/smoke_problem_bounded.log", "benchmark.db", "damage.png",
                             "time.png", "success.png", "summary.md", "summary_condensed.md", "summary_steering.md",
                             "baselines.json"})
        EXPECT_GT(fs::exists(out / file) ? fs::file_size(out / file) : 0u, 0u) << file;
    for (const SmokeProblem &problem : kProblems)
    {
        const std::string log = read(out / "logs" / (problem.name + ".log"));
        for (const char *property : {"tissue damage REAL", "targets reached INTEGER", "punctures INTEGER",
                                     "turns INTEGER", "max target error REAL", "curvature fraction REAL",
                                     "measured damage REAL", "best tissue damage REAL"})
            EXPECT_NE(log.find(property), std::string::npos) << problem.name << ": " << property;
    }
    const std::string summary = read(out / "summary.md");
    EXPECT_NE(summary.find("| smoke_problem | needleplan | 2/2 |"), std::string::npos) << summary;
    EXPECT_NE(summary.find("| smoke_problem_bounded | needleplan | 2/2 |"), std::string::npos) << summary;
    EXPECT_NE(summary.find("independent flexible insertions"), std::string::npos) << summary;
    // The bounded family beside its constant twin, needleplan reaching every target in both.
    const std::string steering = read(out / "summary_steering.md");
    EXPECT_NE(steering.find("| smoke_problem | 3.014 (2/2) → 3.014 (2/2) |"), std::string::npos) << steering;
    const json baselines = json::parse(read(out / "baselines.json"));
    for (const SmokeProblem &problem : kProblems)
        EXPECT_EQ(baselines.at(problem.name).at("steering"), problem.steering);
}

TEST_P(BenchmarkSmokeProblem, EveryReportedAnswerReplays)
{
    const fs::path plans = smokeOutput() / "plans" / GetParam().name;
    ASSERT_TRUE(fs::is_directory(plans));
    // The world of the problem itself: with bounded curvature the replay allows curvatures
    // below 1/R, and only then.
    const replay::World world = replay::worldFromProblemFile(problemFile(GetParam().name));
    ASSERT_EQ(world.steering, GetParam().steering);
    const double tolerance = 0.05;  // the runner's target_tolerance for the baselines
    int ours = 0, theirs = 0;
    for (const auto &entry : fs::directory_iterator(plans))
    {
        const json doc = json::parse(read(entry.path()));
        if (!doc.contains("branches"))
        {
            // needleplan: a docs/format.md plan, through the independent replay.
            const replay::Report report = replay::replayPlan(doc, world);
            EXPECT_TRUE(report.ok) << entry.path() << "\n" << report.summary();
            ++ours;
            continue;
        }
        ++theirs;
        for (const json &branch : doc["branches"])
        {
            const int target = branch["reaches_target"].get<int>();
            ASSERT_GE(target, 1);
            ASSERT_FALSE(branch["states"].empty());
            for (const json &state : branch["states"])
            {
                const Eigen::Vector3d p(state["p"][0].get<double>(), state["p"][1].get<double>(),
                                        state["p"][2].get<double>());
                EXPECT_TRUE((p.array() >= world.tissueMin.array() - 1e-9).all() &&
                            (p.array() <= world.tissueMax.array() + 1e-9).all())
                    << entry.path();
                for (const auto &[centre, radius] : world.spheres)
                    EXPECT_GT((p - centre).norm(), radius) << entry.path();
            }
            const json &last = branch["states"].back()["p"];
            const Eigen::Vector3d tip(last[0].get<double>(), last[1].get<double>(), last[2].get<double>());
            EXPECT_LE((tip - world.targets[std::size_t(target - 1)]).norm(), tolerance + 1e-9) << entry.path();
        }
    }
    EXPECT_EQ(ours, 2);
    EXPECT_EQ(theirs, 6);
}

TEST_P(BenchmarkSmokeProblem, EveryPlannerReportsItsDamageAsOmplsBestCost)
{
    // Planner Arena plots "best cost" over time: every planner of the suite has it.
    const std::vector<PlannerBlock> blocks = plannerBlocks(GetParam().name);
    for (const PlannerBlock &block : blocks)
        EXPECT_NE(std::find(block.progress.begin(), block.progress.end(), "best cost REAL"), block.progress.end())
            << block.name;
    EXPECT_EQ(blocks.size(), 4u);  // needleplan and the three baselines of tests/benchmark/smoke.json
}

TEST_P(BenchmarkSmokeProblem, EveryPlannerPlansTheProblemsModel)
{
    // The model each planner was given, as the log records it: needleplan's parameter steering,
    // the baselines' read-only steering and controls (the curvature fraction is a control of the
    // control baselines exactly when the problem has bounded curvature), and the state space's
    // duty_cycled for all of them.
    const bool bounded = GetParam().steering == "bounded_curvature";
    const std::vector<PlannerBlock> blocks = plannerBlocks(GetParam().name);
    ASSERT_EQ(blocks.size(), 4u);
    ASSERT_NE(needleplanBlock(blocks), nullptr);
    for (const PlannerBlock &block : blocks)
    {
        EXPECT_EQ(block.common.count("steering") ? block.common.at("steering") : "", GetParam().steering) << block.name;
        EXPECT_EQ(block.common.count("duty_cycled") ? block.common.at("duty_cycled") : "", bounded ? "1" : "0")
            << block.name;
        const bool control = block.name.find("sequential RRT (arc steering)") == std::string::npos &&
                             block.name.find("sequential") != std::string::npos;
        if (control)
            EXPECT_EQ(block.common.count("controls") ? block.common.at("controls") : "",
                      bounded ? "insertion_speed spin_rate curvature_fraction" : "insertion_speed spin_rate")
                << block.name;
        // What the answers were inserted with: with constant curvature every length bends at
        // 1/R; with bounded curvature at most that.
        for (const auto &run : block.runs)
        {
            const std::string &fraction = run.at("curvature fraction REAL");
            if (fraction.empty())
                continue;
            if (bounded)
            {
                EXPECT_GE(std::stod(fraction), 0.0) << block.name;
                EXPECT_LE(std::stod(fraction), 1.0 + 1e-9) << block.name;
                // The control baselines draw the curvature fraction uniformly in [0, 1].
                if (control)
                    EXPECT_LT(std::stod(fraction), 1.0 - 1e-6) << block.name;
            }
            else
                EXPECT_NEAR(std::stod(fraction), 1.0, 1e-9) << block.name;
        }
    }
    // needleplan found its plan under the problem's steering on every run.
    for (const auto &run : needleplanBlock(blocks)->runs)
    {
        EXPECT_EQ(run.at("targets reached INTEGER"), "3");
        // 1e-9 R, replayed with each step's curvature
        EXPECT_LE(std::stod(run.at("max target error REAL")), 1e-9 * 1.5);
    }
}

TEST(BenchmarkSmoke, TheBaselinesReachTargetsWithinTheConfigsTolerance)
{
    // The state space the planners share records each one's target tolerance; needleplan's
    // (1e-9 R) must not stay in place for the baselines (0.05), or none of them reaches anything.
    std::size_t reached = 0;
    for (const SmokeProblem &problem : kProblems)
        for (const PlannerBlock &block : plannerBlocks(problem.name))
            if (block.name.find("sequential") != std::string::npos)
                for (const auto &run : block.runs)
                {
                    reached += std::stoul(run.at("targets reached INTEGER"));
                    if (!run.at("max target error REAL").empty())
                        EXPECT_LE(std::stod(run.at("max target error REAL")), 0.05 + 1e-9) << block.name;
                }
    EXPECT_GT(reached, 0u) << "no baseline run of the smoke run reached a target";
}

TEST_P(BenchmarkSmokeProblem, TheBaselinesDamageIsTheLengthTheirStatesWereInsertedAlong)
{
    // The runner measures each baseline's inserted length from its branches' states (screws of
    // the controls, or the space's motions) beside the planner's own sum over its controls.
    for (const PlannerBlock &block : plannerBlocks(GetParam().name))
        for (const auto &run : block.runs)
        {
            if (block.name.find("sequential") == std::string::npos || run.at("tissue damage REAL").empty())
                continue;
            const double damage = std::stod(run.at("tissue damage REAL"));
            EXPECT_NEAR(std::stod(run.at("measured damage REAL")), damage, 1e-9 * damage) << block.name;
        }
}

TEST_P(BenchmarkSmokeProblem, OmplRecordsNeedleplansDamageAsTheSolutionLengthAndTheSolutionAsCorrect)
{
    // needleplan's path is made of the needle's own motions (with bounded curvature arcs of
    // radius R, straight pieces and retractions along either), so OMPL's own check of it
    // (ArcMotionValidator) passes and its length, the sum of the space's distances, is the
    // tissue damage.
    const std::vector<PlannerBlock> blocks = plannerBlocks(GetParam().name);
    const PlannerBlock *ours = needleplanBlock(blocks);
    ASSERT_NE(ours, nullptr);
    for (const auto &run : ours->runs)
    {
        EXPECT_EQ(run.at("correct solution BOOLEAN"), "1");  // OMPL's own check of the path
        const double damage = std::stod(run.at("tissue damage REAL"));
        EXPECT_NEAR(std::stod(run.at("solution length REAL")), damage, 1e-5 * damage);  // OMPL prints six digits
    }
    EXPECT_EQ(ours->runs.size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(BothSteerings, BenchmarkSmokeProblem, testing::ValuesIn(kProblems),
                         [](const testing::TestParamInfo<SmokeProblem> &info) {
                             return info.param.steering == "bounded_curvature" ? std::string("Bounded")
                                                                               : std::string("Constant");
                         });
