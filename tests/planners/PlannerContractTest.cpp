// MultiTargetInsertionPlanner keeps OMPL's contract: a worker's exception reaches the caller,
// progress properties are live and safe to read from another thread while solve() runs, a stop
// is honoured inside a port, and a new problem or parameter means a new search.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/OmplSetup.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

using namespace needleplan;
using testing_support::examplePath;
namespace ob = ompl::base;

namespace
{
    /** A problem planned through OMPL with the user's state validity checker \e checker. */
    struct OmplProblem
    {
        Problem problem;
        ob::SpaceInformationPtr si;
        ob::ProblemDefinitionPtr pdef;
        std::shared_ptr<MultiTargetInsertionPlanner> planner;

        OmplProblem(Problem p, const ob::StateValidityCheckerFn &checker) : problem(std::move(p))
        {
            testing_support::quietOmpl();
            si = std::make_shared<ob::SpaceInformation>(makeNeedleStateSpace(problem));
            si->setStateValidityChecker(checker);
            si->setup();
            pdef = std::make_shared<ob::ProblemDefinition>(si);
            planner = std::make_shared<MultiTargetInsertionPlanner>(si);
            planner->setProblemDefinition(pdef);
            applyProblem(problem, *pdef, *planner);
            planner->setup();
        }

        void expectReplays() const
        {
            const replay::Report report = testing_support::replayInProblem(planner->getPlan(), problem);
            EXPECT_TRUE(report.ok) << report.summary();
        }
    };

    Problem exampleOne()
    {
        return readProblemFile(examplePath("paper_example1.json"));
    }

    /** Example 1 on an 11 x 11 grid: the same questions as on the paper's, four times faster. */
    Problem coarseExampleOne()
    {
        Problem problem = exampleOne();
        problem.ports.nx = problem.ports.ny = 11;
        return problem;
    }

    double secondsSince(std::chrono::steady_clock::time_point start)
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    class WorkerExceptions : public testing::TestWithParam<unsigned>
    {
    };
}  // namespace

TEST_P(WorkerExceptions, ReachTheCallerAndTheSearchResumesAfterwards)
{
    std::atomic<int> calls{0};
    OmplProblem example(coarseExampleOne(), [&calls](const ob::State *) {
        if (++calls == 100)
            throw std::runtime_error("the user's checker failed");
        return true;
    });
    example.planner->setThreads(GetParam());
    try
    {
        example.planner->solve(ob::timedPlannerTerminationCondition(120.0));
        FAIL() << "the checker's exception was lost";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_STREQ(e.what(), "the user's checker failed");
    }
    EXPECT_LT(example.planner->getPortsSearched(), example.planner->getPortCount());
    // The ports searched before stay searched; the rest is searched on the next call, and the
    // answer is the CLI's, to the last digit.
    ASSERT_EQ(example.planner->solve(ob::timedPlannerTerminationCondition(120.0)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(example.planner->getPortsSearched(), example.planner->getPortCount());
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(solveProblem(coarseExampleOne(), 1).plan));
    example.expectReplays();
}

INSTANTIATE_TEST_SUITE_P(Threads, WorkerExceptions, testing::Values(1u, 2u));

TEST(PlannerContract, ProgressPropertiesAreLiveAndSafeToReadDuringSolve)
{
    OmplProblem example(exampleOne(), [](const ob::State *) { return true; });
    example.planner->setThreads(2);
    std::atomic<bool> done{false};
    std::vector<long> seen;
    std::thread reader([&] {
        // As OMPL's Benchmark does: every property, from its own thread, while solve() runs.
        while (!done)
        {
            for (const auto &[name, property] : example.planner->getPlannerProgressProperties())
                if (name == "ports searched INTEGER")
                    seen.push_back(std::stol(property()));
                else
                    (void)property();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    });
    const ob::PlannerStatus status = example.planner->solve(ob::timedPlannerTerminationCondition(120.0));
    done = true;
    reader.join();
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_FALSE(seen.empty());
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    // Seen between the first port and the last: the count grows while the solve runs.
    const std::size_t ports = example.planner->getPortCount();
    EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [ports](long n) { return n > 0 && std::size_t(n) < ports; }));
}

TEST(PlannerContract, AStopInsideAPortOfTenTargetsIsHonouredAtOnceWithTheBestPlanSoFar)
{
    RandomProblemSpec spec;
    spec.targets = 10;
    spec.seed = 1;
    spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 5, 5};
    spec.rotationSamples = 61;
    Problem problem = randomProblem(spec);
    problem.orderSearch = OrderSearch::BranchAndBound;  // one port takes tens of seconds
    OmplProblem example(problem, [](const ob::State *) { return true; });
    example.planner->setThreads(1);
    const auto start = std::chrono::steady_clock::now();
    std::optional<std::chrono::steady_clock::time_point> fired;
    const ob::PlannerStatus status = example.planner->solve(ob::PlannerTerminationCondition([&] {
        if (!fired && secondsSince(start) > 0.1)
            fired = std::chrono::steady_clock::now();
        return fired.has_value();
    }));
    ASSERT_TRUE(fired.has_value());
    const double afterStop = secondsSince(*fired);
#ifdef NEEDLEPLAN_SANITIZED
    EXPECT_LT(afterStop, 2.0);  // instrumented code is several times slower
#else
    // One port takes tens of seconds: a stop honoured within a second was honoured inside the
    // port (a tighter bound only measures how loaded the machine running the suite is).
    EXPECT_LT(afterStop, 1.0) << "the stop was asked for and not honoured";
#endif
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();
    EXPECT_EQ(example.planner->getPortsSearched(), 0u);  // the first port was cut short
    example.expectReplays();
}

TEST(PlannerContract, ANewProblemGoalOrParameterMeansANewSearch)
{
    OmplProblem example(coarseExampleOne(), [](const ob::State *) { return true; });
    example.planner->setThreads(2);
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const std::string first = planToJson(example.planner->getPlan());

    // A new problem definition with two of the targets: the plan reaches those.
    Problem two = coarseExampleOne();
    two.targets.pop_back();
    auto pdef = std::make_shared<ob::ProblemDefinition>(example.si);
    example.planner->setProblemDefinition(pdef);
    applyProblem(two, *pdef, *example.planner);
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(solveProblem(two, 2).plan));

    // The same problem definition with another goal.
    example.problem = two;
    applyProblem(coarseExampleOne(), *pdef, *example.planner);
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), first);

    // A changed parameter.
    Problem coarse = coarseExampleOne();
    coarse.rotationSamples = 31;
    example.planner->params().setParam("rotation_samples", "31");
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(solveProblem(coarse, 2).plan));
    EXPECT_NE(planToJson(example.planner->getPlan()), first);
}

TEST(PlannerContract, TheBeamsImprovedAnswerIsTheClisAndAnotherSolveKeepsIt)
{
    // The beam's final improvement lives in PortSweep, which the CLI's search and the planner
    // share: the planner's answer is the CLI's, and a solve() after the last port changes nothing.
    Problem problem = exampleOne();
    problem.orderSearch = OrderSearch::Beam;
    problem.ports.nx = problem.ports.ny = 5;
    OmplProblem example(problem, [](const ob::State *) { return true; });
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(example.planner->getPortsSearched(), example.planner->getPortCount());
    const std::string plan = planToJson(example.planner->getPlan());
    EXPECT_EQ(plan, planToJson(solveProblem(problem, 1).plan));
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), plan);
    example.expectReplays();
}

TEST(PlannerContract, SetParamRefusesEveryValueOutsideItsRangeAndKeepsTheOldOne)
{
    OmplProblem ompl(coarseExampleOne(), [](const ob::State *) { return true; });
    ob::ParamSet &params = ompl.planner->params();
    // OMPL's own reading of an unsigned wraps ("-1" to 4294967295, "4294967296" to 0): each is
    // read whole instead, and refused.
    const std::vector<std::pair<std::string, std::vector<std::string>>> refused = {
        {"rotation_samples", {"0", "-1", "100001", "4294967297", "-4294967295", "31x", " 31", "3.5", ""}},
        {"beam_width", {"0", "-1", "1000001"}},
        {"threads", {"-1", "257", "4294967296", "99999999999999999999"}},
        {"intermediate_turns", {"4", "-1"}},
        {"intermediate_rotations", {"0", "3601", "-1"}},
        {"port_grid_x", {"0", "-1", "1000001"}},
        {"port_grid_y", {"0", "-1", "1000001"}},
        {"steering", {"duty_cycled", ""}},
        {"order_search", {"bogus", "Beam"}},
    };
    for (const auto &[name, values] : refused)
        for (const std::string &value : values)
        {
            const std::string before = params.getParam(name)->getValue();
            EXPECT_FALSE(params.setParam(name, value)) << name << " = '" << value << "'";
            EXPECT_EQ(params.getParam(name)->getValue(), before) << name << " = '" << value << "'";
        }
    // 1000 x 1001 ports are more than a grid may have; a count above 1 on an empty range is none.
    EXPECT_TRUE(params.setParam("port_grid_x", "1000"));
    EXPECT_FALSE(params.setParam("port_grid_y", "1001"));
    EXPECT_TRUE(params.setParam("port_grid_x", "11"));
    ompl.planner->setPortRegion(PortGrid{0.3, 0.3, 0.0, 1.0, 0.0, 1, 11});
    EXPECT_FALSE(params.setParam("port_grid_x", "5"));
    EXPECT_EQ(ompl.planner->getPortGridX(), 1u);
    EXPECT_THROW(ompl.planner->setPortRegion(PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 1, 11}), std::invalid_argument);
    EXPECT_THROW(ompl.planner->setRotationSamples(0), std::invalid_argument);
    // Values within the ranges are taken, and the plan is the CLI's with them.
    EXPECT_TRUE(params.setParam("rotation_samples", "31"));
    EXPECT_TRUE(params.setParam("threads", "2"));
    EXPECT_EQ(ompl.planner->getRotationSamples(), 31u);
    ompl.planner->setPortRegion(ompl.problem.ports);
    ASSERT_EQ(ompl.planner->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    Problem same = ompl.problem;
    same.rotationSamples = 31;
    EXPECT_EQ(planToJson(ompl.planner->getPlan()), planToJson(solveProblem(same, 1).plan));
    ompl.expectReplays();
}

namespace
{
    /** A user's objective that is not the tissue damage: each motion of the path costs 1. */
    class MotionCount : public ob::OptimizationObjective
    {
    public:
        explicit MotionCount(const ob::SpaceInformationPtr &si) : ob::OptimizationObjective(si)
        {
        }
        ob::Cost stateCost(const ob::State *) const override
        {
            return ob::Cost(0.0);
        }
        ob::Cost motionCost(const ob::State *, const ob::State *) const override
        {
            return ob::Cost(1.0);
        }
    };
}  // namespace

TEST(PlannerContract, UnderAnotherObjectiveTheCostIsThePathsAndItsThresholdDoesNotStopTheDamageSearch)
{
    OmplProblem ompl(coarseExampleOne(), [](const ob::State *) { return true; });
    auto objective = std::make_shared<MotionCount>(ompl.si);
    objective->setCostThreshold(ob::Cost(10.0));  // the plan's path has far more motions
    ompl.pdef->setOptimizationObjective(objective);
    ompl.planner->setThreads(2);
    ASSERT_EQ(ompl.planner->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    // Every port searched: a threshold on another cost cannot be judged from the damage.
    EXPECT_EQ(ompl.planner->getPortsSearched(), ompl.planner->getPortCount());
    const ob::PathPtr path = ompl.pdef->getSolutionPath();
    const double motions = double(path->as<ompl::geometric::PathGeometric>()->getStateCount() - 1);
    EXPECT_EQ(path->cost(objective).value(), motions);
    EXPECT_EQ(ompl.planner->getBestCost(), motions);
    EXPECT_EQ(std::stod(ompl.planner->getPlannerProgressProperties().at("best cost REAL")()), motions);
    EXPECT_NE(ompl.planner->getBestDamage(), motions);
    const std::vector<ob::PlannerSolution> solutions = ompl.pdef->getSolutions();
    ASSERT_FALSE(solutions.empty());
    EXPECT_EQ(solutions.front().cost_.value(), motions);
    EXPECT_FALSE(solutions.front().optimized_);  // the threshold is not met
    EXPECT_EQ(planToJson(ompl.planner->getPlan()), planToJson(solveProblem(ompl.problem, 1).plan));
    ompl.expectReplays();
}

TEST(PlannerContract, AGoalMadeLaterOnTheSameSpaceNeverSatisfiesAnEarlierOneByItsTargets)
{
    OmplProblem ompl(coarseExampleOne(), [](const ob::State *) { return true; });
    const std::vector<Eigen::Vector3d> &targets = ompl.problem.targets;
    const MultiTargetGoal first(ompl.si, targets, 1e-6);
    ob::ScopedState<> state(ompl.si);
    state.random();
    auto placeAt = [&state](const Eigen::Vector3d &p, std::uint32_t reached) {
        state->as<ob::SE3StateSpace::StateType>()->setXYZ(p.x(), p.y(), p.z());
        NeedleStateSpace::setReached(state.get(), reached);
    };
    // A later goal of one other target: its state satisfies it, never the first goal.
    const Eigen::Vector3d elsewhere(0.5, 0.5, 1.0);
    const MultiTargetGoal other(ompl.si, {elsewhere}, 1e-6);
    placeAt(elsewhere, 1u);
    EXPECT_TRUE(other.isSatisfied(state.get()));
    EXPECT_FALSE(first.isSatisfied(state.get()));
    placeAt(targets[2], 1u);
    EXPECT_FALSE(first.isSatisfied(state.get()));
    double distance = 0.0;
    EXPECT_FALSE(first.isSatisfied(state.get(), &distance));
    EXPECT_GT(distance, 0.0);
    // A later goal of the same targets in another order: the first reads its bits there.
    const MultiTargetGoal reversed(ompl.si, {targets[2], targets[1], targets[0]}, 1e-6);
    placeAt(targets[0], 7u);
    EXPECT_TRUE(first.isSatisfied(state.get()));
    EXPECT_TRUE(reversed.isSatisfied(state.get()));
    placeAt(targets[0], 3u);  // the reversed order's first two: targets 3 and 2
    EXPECT_FALSE(first.isSatisfied(state.get()));
    EXPECT_FALSE(reversed.isSatisfied(state.get()));
}

TEST(PlannerContract, WithIntermediateTurnsOnlyTheTargetsAreGoalVerticesOfThePlannerData)
{
    Problem problem = exampleOne();
    problem.ports.nx = problem.ports.ny = 3;
    problem.rotationSamples = 31;
    problem.intermediateTurns = 1;
    problem.intermediateRotations = 12;
    OmplProblem ompl(problem, [](const ob::State *) { return true; });
    ompl.planner->setThreads(2);
    ASSERT_EQ(ompl.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    ompl.expectReplays();
    const Plan &plan = ompl.planner->getPlan();
    const auto turnEnds = std::count_if(plan.steps.begin(), plan.steps.end(), [](const PlanStep &step) {
        return step.action == PlanStep::Action::Insert && step.reachesTarget == 0;
    });
    ASSERT_GT(turnEnds, 0) << "the plan should turn on the way to a target";
    ob::PlannerData data(ompl.si);
    ompl.planner->getPlannerData(data);
    ASSERT_EQ(data.numGoalVertices(), problem.targets.size());
    unsigned satisfying = 0;
    for (unsigned g = 0; g < data.numGoalVertices(); ++g)
    {
        const Eigen::Vector3d at = NeedleStateSpace::getTipFrame(data.getGoalVertex(g).getState()).position();
        const bool onATarget =
            std::any_of(problem.targets.begin(), problem.targets.end(),
                        [&](const Eigen::Vector3d &t) { return (t - at).norm() <= 1e-9 * problem.radius; });
        EXPECT_TRUE(onATarget) << at.transpose();
        satisfying += ompl.pdef->getGoal()->isSatisfied(data.getGoalVertex(g).getState()) ? 1 : 0;
    }
    EXPECT_EQ(satisfying, 1u);

    // A goal made later on the same space renumbers the targets the states record: the next
    // solve() searches again, for its own goal, and its path satisfies it.
    const MultiTargetGoal other(ompl.si, {problem.targets[0] + Eigen::Vector3d(0.01, 0.0, 0.0)}, 1e-6);
    ompl.planner->setThreads(2);
    ASSERT_EQ(ompl.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    auto *path = ompl.pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    EXPECT_TRUE(ompl.pdef->getGoal()->isSatisfied(path->getStates().back()));
}
