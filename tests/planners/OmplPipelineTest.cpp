// MultiTargetInsertionPlanner in an existing OMPL pipeline: SimpleSetup, solve, OMPL's path
// simplifiers, TissueDamageObjective, planner data; stock planners on the multi-target goal.
// Every path is replayed independently (tests/support/PathReplay.h) before and after.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/planners/TissueDamageObjective.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/statespaces/EnvironmentValidityChecker.h"
#include "needleplan/validity/FclArcValidator.h"
#include "needleplan/validity/ObstacleEnvironment.h"
#include "support/OmplSetup.h"
#include "support/PathReplay.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace needleplan;
using testing_support::examplePath;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    struct PipelineCase
    {
        std::string name;
        std::function<Problem()> problem;
        bool obstacles;  // EnvironmentValidityChecker and an FCL ArcMotionValidator
    };

    std::ostream &operator<<(std::ostream &out, const PipelineCase &c)
    {
        return out << c.name;
    }

    Problem fiveRandomTargets()
    {
        RandomProblemSpec spec;
        spec.targets = 5;
        spec.seed = 11;
        spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 5, 5};
        spec.rotationSamples = 61;
        return randomProblem(spec);
    }

    /** A SimpleSetup as a user builds one, with the problem's targets and port region. */
    struct Pipeline
    {
        Problem problem;
        og::SimpleSetup ss;
        std::shared_ptr<MultiTargetInsertionPlanner> planner;

        explicit Pipeline(const PipelineCase &c) : problem(c.problem()), ss(makeNeedleStateSpace(problem))
        {
            testing_support::quietOmpl();
            const ob::SpaceInformationPtr si = ss.getSpaceInformation();
            if (c.obstacles)
            {
                auto environment = std::make_shared<ObstacleEnvironment>(problem.spheres, std::vector<AlignedBox>{},
                                                                         std::vector<TriangleMesh>{});
                ss.setStateValidityChecker(
                    std::make_shared<EnvironmentValidityChecker>(si, environment, 0.0, problem.ports.z));
                si->setMotionValidator(std::make_shared<ArcMotionValidator>(
                    si, std::make_shared<FclArcValidator>(environment, 0.0, 1e-4)));
            }
            else
                ss.setStateValidityChecker([](const ob::State *) { return true; });
            planner = std::make_shared<MultiTargetInsertionPlanner>(si);
            ss.setPlanner(planner);
            applyProblem(problem, *ss.getProblemDefinition(), *planner);
            // As a SimpleSetup user sets it (OMPL 1.5.2 makes its path simplifier in setGoal()).
            ss.setGoal(ss.getProblemDefinition()->getGoal());
            planner->setThreads(2);
        }

        std::vector<testing_support::Pose> poses(const og::PathGeometric &path) const
        {
            std::vector<testing_support::Pose> out;
            for (std::size_t i = 0; i < path.getStateCount(); ++i)
            {
                const ob::State *state = path.getState(unsigned(i));
                const TipFrame tip = NeedleStateSpace::getTipFrame(state);
                out.push_back({tip.position(), tip.heading(), tip.bevel()});
            }
            return out;
        }

        std::vector<Eigen::Vector3d> targetsInOrder() const
        {
            std::vector<Eigen::Vector3d> ordered;
            for (int target : planner->getPlan().order)
                ordered.push_back(problem.targets[std::size_t(target - 1)]);
            return ordered;
        }

        double damageOf(const og::PathGeometric &path) const
        {
            return path.cost(ss.getOptimizationObjective()).value();
        }

        /** The independent replay: needle motions only, every target in the plan's order to
            1e-9 R, in the tissue, and the forward length equal to the objective's cost. */
        void expectExecutable(const og::PathGeometric &path, const std::string &what) const
        {
            const testing_support::PathReport report =
                testing_support::replayPath(poses(path), problem.radius, targetsInOrder(), problem.tissue->min,
                                            problem.tissue->max);
            EXPECT_TRUE(report.ok) << what << ":\n" << report.failures;
            EXPECT_NEAR(report.inserted, damageOf(path), 1e-9) << what;
            EXPECT_TRUE(
                ss.getProblemDefinition()->getGoal()->isSatisfied(path.getState(unsigned(path.getStateCount() - 1))))
                << what;
            EXPECT_TRUE(path.check()) << what;
        }
    };

    class OmplPipeline : public testing::TestWithParam<PipelineCase>
    {
    };
}  // namespace

TEST_P(OmplPipeline, SimplifySolutionKeepsEveryTargetAndTheDamage)
{
    Pipeline pipeline(GetParam());
    ASSERT_EQ(pipeline.ss.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const Plan plan = pipeline.planner->getPlan();
    ASSERT_TRUE(plan.feasible);
    // The planner installed the objective, and its path costs the plan's damage.
    ASSERT_TRUE(std::dynamic_pointer_cast<TissueDamageObjective>(pipeline.ss.getOptimizationObjective()));
    const og::PathGeometric before = pipeline.ss.getSolutionPath();
    EXPECT_NEAR(pipeline.damageOf(before), plan.tissueDamage, 1e-9);
    EXPECT_NEAR(before.length(), plan.tissueDamage, 1e-9);  // OMPL's length, as the Benchmark records it
    pipeline.expectExecutable(before, "before");
    const replay::Report library = testing_support::replayLibraryPlan(
        plan, replay::worldFromProblem(nlohmann::json::parse(problemToJson(pipeline.problem)),
                                       NEEDLEPLAN_SOURCE_DIR "/examples"));
    EXPECT_TRUE(library.ok) << library.summary();

    pipeline.ss.simplifySolution();
    const og::PathGeometric &after = pipeline.ss.getSolutionPath();
    pipeline.expectExecutable(after, "after simplifySolution");
    EXPECT_LT(after.getStateCount(), before.getStateCount());  // it did simplify
    EXPECT_LE(pipeline.damageOf(after), plan.tissueDamage + 1e-9);
    EXPECT_NEAR(pipeline.damageOf(after), plan.tissueDamage, 1e-9);
}

TEST_P(OmplPipeline, EachPathSimplifierOperationKeepsThePlan)
{
    Pipeline pipeline(GetParam());
    ASSERT_EQ(pipeline.ss.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const double damage = pipeline.planner->getPlan().tissueDamage;
    const ob::SpaceInformationPtr &si = pipeline.ss.getSpaceInformation();
    og::PathSimplifier simplifier(si, pipeline.ss.getGoal(), pipeline.ss.getOptimizationObjective());
    const std::vector<std::pair<std::string, std::function<void(og::PathGeometric &)>>> operations{
        {"reduceVertices", [&](og::PathGeometric &p) { simplifier.reduceVertices(p); }},
        {"shortcutPath", [&](og::PathGeometric &p) { simplifier.shortcutPath(p); }},
        {"collapseCloseVertices", [&](og::PathGeometric &p) { simplifier.collapseCloseVertices(p); }},
        {"smoothBSpline", [&](og::PathGeometric &p) { simplifier.smoothBSpline(p); }},
        {"simplifyMax", [&](og::PathGeometric &p) { simplifier.simplifyMax(p); }},
    };
    for (const auto &[name, operation] : operations)
    {
        og::PathGeometric path = pipeline.ss.getSolutionPath();
        operation(path);
        pipeline.expectExecutable(path, name);
        EXPECT_LE(pipeline.damageOf(path), damage + 1e-9) << name;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Problems, OmplPipeline,
    testing::Values(
        PipelineCase{"ExampleOne", [] { return readProblemFile(examplePath("paper_example1.json")); }, false},
        PipelineCase{"ExampleTwoWithFcl", [] { return readProblemFile(examplePath("paper_example2.json")); }, true},
        PipelineCase{"FiveRandomTargets", fiveRandomTargets, false},
        PipelineCase{"IntermediateTurnRing", [] { return readProblemFile(examplePath("ring_of_spheres.json")); },
                     true}),
    [](const testing::TestParamInfo<PipelineCase> &info) { return info.param.name; });

TEST(OmplPipelineOnly, ACostThresholdStopsAtTheFirstGoodEnoughPlan)
{
    Pipeline pipeline({"ExampleOne", [] { return readProblemFile(examplePath("paper_example1.json")); }, false});
    pipeline.planner->setThreads(1);
    auto objective = std::make_shared<TissueDamageObjective>(pipeline.ss.getSpaceInformation());
    objective->setCostThreshold(ob::Cost(10.0));  // any plan of Example 1 is better
    pipeline.ss.setOptimizationObjective(objective);
    ASSERT_EQ(pipeline.ss.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_LT(pipeline.planner->getPortsSearched(), pipeline.planner->getPortCount());
    EXPECT_LT(pipeline.planner->getPlan().tissueDamage, 10.0);
    pipeline.expectExecutable(pipeline.ss.getSolutionPath(), "threshold");
}

TEST(OmplPipelineOnly, PlannerDataIsATreeAndPrintsAsGraphMl)
{
    Pipeline pipeline({"ExampleOne", [] { return readProblemFile(examplePath("paper_example1.json")); }, false});
    ASSERT_EQ(pipeline.ss.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(pipeline.ss.getSpaceInformation());
    pipeline.ss.getPlannerData(data);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), pipeline.problem.targets.size());
    EXPECT_EQ(data.numEdges() + 1, data.numVertices());  // a tree
    std::ostringstream graphml;
    data.printGraphML(graphml);
    const std::string text = graphml.str();
    EXPECT_NE(text.find("<graphml"), std::string::npos);
    EXPECT_GE(std::count(text.begin(), text.end(), '\n'), long(data.numVertices()));
}

TEST(OmplPipelineOnly, AStockRrtOnTheMultiTargetGoalReportsSuccessOnlyWithEveryTargetReached)
{
    // Two targets on the needle's way from the port (duty-cycled, so straight is allowed), a
    // generous tolerance: the stock RRT solves it, and its exact solution must pass both.
    testing_support::quietOmpl();
    int solved = 0;
    for (int attempt = 1; attempt <= 3; ++attempt)
    {
        auto space =
            testing_support::needleSpace(0.8, true, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
        og::SimpleSetup ss(space);
        const ob::SpaceInformationPtr si = ss.getSpaceInformation();
        ss.setStateValidityChecker([](const ob::State *) { return true; });
        si->setMotionValidator(std::make_shared<ArcMotionValidator>(si));
        const std::vector<Eigen::Vector3d> targets{{0.05, 0.0, 0.5}, {0.1, 0.05, 1.0}};
        const double tolerance = 0.1;
        ss.setGoal(std::make_shared<MultiTargetGoal>(si, targets, tolerance));
        const TipFrame port(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
        const ob::PlannerStatus status = testing_support::solveWithRrt(ss, port, 5000);
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
            continue;
        ++solved;
        // From the poses alone: every edge is one needle motion the needle can make (checked by
        // OMPL's own path check with the arc motion validator), and the tip passes within the
        // tolerance of both targets, the goal's last one at the end.
        og::PathGeometric &path = ss.getSolutionPath();
        EXPECT_TRUE(path.check()) << "attempt " << attempt;
        for (const Eigen::Vector3d &target : targets)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const ob::State *state : path.getStates())
                nearest = std::min(nearest, (NeedleStateSpace::getTipFrame(state).position() - target).norm());
            EXPECT_LE(nearest, tolerance + 1e-12) << "attempt " << attempt;
        }
    }
    EXPECT_GT(solved, 0) << "the check above never ran";
}
