// MultiTargetInsertionPlanner through the OMPL API: the CLI's plan for Example 1, anytime
// stopping and resuming, user validity checkers, parameters, planner data and start-state ports.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/OmplSetup.h"
#include "support/PathReplay.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>

using namespace needleplan;
using testing_support::examplePath;
using testing_support::replayLibraryPlan;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    /** Example 1 in OMPL terms: the tissue box as the space's bounds, the targets as the goal. */
    struct OmplExample
    {
        Problem problem;
        std::shared_ptr<NeedleStateSpace> space;
        ob::SpaceInformationPtr si;
        ob::ProblemDefinitionPtr pdef;
        std::shared_ptr<MultiTargetInsertionPlanner> planner;

        explicit OmplExample(const std::string &file, const ob::StateValidityCheckerFn &checker = {})
          : problem(readProblemFile(examplePath(file)))
        {
            testing_support::quietOmpl();
            space = makeNeedleStateSpace(problem);
            si = std::make_shared<ob::SpaceInformation>(space);
            si->setStateValidityChecker(checker ? checker : [](const ob::State *) { return true; });
            si->setup();
            pdef = std::make_shared<ob::ProblemDefinition>(si);
            planner = std::make_shared<MultiTargetInsertionPlanner>(si);
            planner->setProblemDefinition(pdef);
            applyProblem(problem, *pdef, *planner);
            planner->setThreads(2);
            planner->setup();
        }

        std::vector<testing_support::Pose> poses() const
        {
            std::vector<testing_support::Pose> out;
            for (const ob::State *state : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
            {
                const auto *s = state->as<ob::SE3StateSpace::StateType>();
                const auto &r = s->rotation();
                const Eigen::Matrix3d m = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
                out.push_back({Eigen::Vector3d(s->getX(), s->getY(), s->getZ()), m.col(2), m.col(0)});
            }
            return out;
        }

        std::vector<Eigen::Vector3d> targetsInOrder(const Plan &plan) const
        {
            std::vector<Eigen::Vector3d> ordered;
            for (int target : plan.order)
                ordered.push_back(problem.targets[std::size_t(target - 1)]);
            return ordered;
        }

        testing_support::PathReport replaySolutionPath() const
        {
            return testing_support::replayPath(poses(), problem.radius, targetsInOrder(planner->getPlan()),
                                               problem.tissue->min, problem.tissue->max);
        }
    };

    const Solution &cliSolution()
    {
        static const Solution solution = solveProblem(readProblemFile(examplePath("paper_example1.json")), 2);
        return solution;
    }
}  // namespace

TEST(MultiTargetInsertionPlanner, GivesTheCliPlanForExampleOneThroughOmpl)
{
    OmplExample example("paper_example1.json");
    const ob::PlannerStatus status = example.planner->solve(ob::timedPlannerTerminationCondition(120.0));
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    const Plan &plan = example.planner->getPlan();
    const Plan &cli = cliSolution().plan;
    ASSERT_TRUE(plan.feasible);
    EXPECT_EQ(plan.order, cli.order);
    EXPECT_NEAR(plan.tissueDamage, cli.tissueDamage, 1e-9);
    EXPECT_EQ(plan.port, cli.port);
    EXPECT_EQ(planToJson(plan), planToJson(cli));

    const replay::Report report =
        replayLibraryPlan(plan, replay::worldFromProblemFile(examplePath("paper_example1.json")));
    EXPECT_TRUE(report.ok) << report.summary();

    // The PathGeometric: every step a piece of one circle or a spin, each target met in order,
    // and its forward length is the tissue damage.
    const testing_support::PathReport path = example.replaySolutionPath();
    EXPECT_TRUE(path.ok) << path.failures;
    EXPECT_NEAR(path.inserted, plan.tissueDamage, 1e-9);
    EXPECT_NEAR(path.retracted, plan.retractionLength, 1e-9);
    EXPECT_EQ(path.spins, plan.turns);
    EXPECT_FALSE(example.pdef->hasApproximateSolution());
    EXPECT_EQ(example.planner->getPortsSearched(), example.problem.ports.size());
}

TEST(MultiTargetInsertionPlanner, StopsWhenToldWithTheBestPlanSoFarThenResumes)
{
    OmplExample example("paper_example1.json");
    example.planner->setThreads(1);
    // The condition reads the live progress property, as OMPL's Benchmark would.
    const auto &planner = *example.planner;
    const ob::PlannerStatus early = example.planner->solve(
        ob::PlannerTerminationCondition([&planner] { return planner.getPortsSearched() >= 60; }));
    // A plan that reaches every target is exact in OMPL's terms, optimised or not.
    ASSERT_EQ(early, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(example.planner->getPortsSearched(), 60u);
    EXPECT_FALSE(example.pdef->hasApproximateSolution());
    const Plan first = example.planner->getPlan();
    ASSERT_TRUE(first.feasible);
    EXPECT_GE(first.tissueDamage, cliSolution().plan.tissueDamage - 1e-12);
    EXPECT_EQ(example.planner->getBestDamage(), first.tissueDamage);
    const replay::Report report =
        replayLibraryPlan(first, replay::worldFromProblemFile(examplePath("paper_example1.json")));
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_TRUE(example.replaySolutionPath().ok);

    // A second solve() resumes from port 61 and ends at the grid optimum.
    const ob::PlannerStatus rest = example.planner->solve(ob::timedPlannerTerminationCondition(120.0));
    EXPECT_EQ(rest, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(cliSolution().plan));
}

TEST(MultiTargetInsertionPlanner, TimesOutWithoutAPlanWhenStoppedAtOnce)
{
    OmplExample example("paper_example1.json");
    const ob::PlannerStatus status = example.planner->solve(ob::PlannerTerminationCondition([] { return true; }));
    EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT);
    EXPECT_FALSE(example.planner->getPlan().feasible);
    EXPECT_FALSE(example.pdef->hasSolution());
}

TEST(MultiTargetInsertionPlanner, NeverReturnsAnArcThroughARegionTheUsersCheckerForbids)
{
    // Forbid a ball on the unconstrained optimum's first arc.
    const InsertionChain &optimum = *cliSolution().search.best;
    const Eigen::Vector3d centre = optimum.arcs[0].arc.pointAt(0.5 * optimum.arcs[0].arc.angle);
    const double radius = 0.08;
    OmplExample example("paper_example1.json", [centre, radius](const ob::State *state) {
        const auto *s = state->as<ob::SE3StateSpace::StateType>();
        return (Eigen::Vector3d(s->getX(), s->getY(), s->getZ()) - centre).norm() > radius;
    });
    example.si->setStateValidityCheckingResolution(0.002);
    example.si->setup();
    example.planner->clear();
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const Plan &plan = example.planner->getPlan();
    EXPECT_GT(plan.tissueDamage, cliSolution().plan.tissueDamage + 1e-6);

    // Every path state is allowed, and the dense independent replay stays clear of the ball
    // shrunk by half the checking spacing (the resolution the opaque checker is sampled at).
    for (const ob::State *state : example.pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
        EXPECT_TRUE(example.si->isValid(state));
    replay::World world = replay::worldFromProblemFile(examplePath("paper_example1.json"));
    world.spheres.emplace_back(centre, radius - 0.5 * example.space->getLongestValidSegmentLength());
    const replay::Report report = replayLibraryPlan(plan, world);
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_GT(report.minClearance, 0.0);
    EXPECT_TRUE(example.replaySolutionPath().ok);
}

TEST(MultiTargetInsertionPlanner, SettingsAreOmplParametersAndDataIsATreeOfArcs)
{
    OmplExample example("paper_example1.json");
    ob::ParamSet &params = example.planner->params();
    for (const char *name :
         {"rotation_samples", "reachability_filter", "tree_of_arcs", "threads", "port_grid_x", "port_grid_y"})
        EXPECT_TRUE(params.hasParam(name)) << name;
    EXPECT_TRUE(params.setParam("rotation_samples", "91"));
    EXPECT_TRUE(params.setParam("port_grid_x", "11"));
    EXPECT_TRUE(params.setParam("port_grid_y", "11"));
    EXPECT_FALSE(params.setParam("rotation_samples", "0"));  // refused: the value stays
    EXPECT_EQ(example.planner->getRotationSamples(), 91u);
    const auto &progress = example.planner->getPlannerProgressProperties();
    EXPECT_EQ(progress.count("best tissue damage REAL"), 1u);
    ASSERT_EQ(example.planner->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(example.planner->getPortCount(), 121u);
    EXPECT_EQ(std::stod(progress.at("best tissue damage REAL")()), example.planner->getPlan().tissueDamage);

    // The same settings through the library's own search.
    Problem coarse = example.problem;
    coarse.rotationSamples = 91;
    coarse.ports.nx = coarse.ports.ny = 11;
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(solveProblem(coarse, 2).plan));

    ob::PlannerData data(example.si);
    example.planner->getPlannerData(data);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 3u);
    EXPECT_EQ(data.numVertices(), 6u);  // port, two turning points, three targets
    EXPECT_EQ(data.numEdges(), 5u);
    // Each vertex records the targets reached when the needle gets there: the last target's
    // satisfies the goal, the others do not.
    unsigned satisfying = 0;
    for (unsigned g = 0; g < data.numGoalVertices(); ++g)
        satisfying += example.pdef->getGoal()->isSatisfied(data.getGoalVertex(g).getState()) ? 1 : 0;
    EXPECT_EQ(satisfying, 1u);
    EXPECT_EQ(NeedleStateSpace::getReached(data.getStartVertex(0).getState()), 0u);
    double length = 0.0;
    for (unsigned v = 0; v < data.numVertices(); ++v)
    {
        std::map<unsigned, const ob::PlannerDataEdge *> edges;
        data.getEdges(v, edges);
        for (const auto &edge : edges)
        {
            ob::Cost weight;
            ASSERT_TRUE(data.getEdgeWeight(v, edge.first, &weight));
            length += weight.value();
        }
    }
    EXPECT_NEAR(length, example.planner->getPlan().tissueDamage, 1e-12);
}

TEST(MultiTargetInsertionPlanner, TenTargetsGoToTheBeamSearchAndTheOrderSearchIsAParameter)
{
    OmplExample example("seed_cloud_10.json");  // its sphere is not in this checker
    ob::ParamSet &params = example.planner->params();
    EXPECT_EQ(params.getParam("order_search")->getValue(), "auto");
    EXPECT_TRUE(params.setParam("port_grid_x", "3"));
    EXPECT_TRUE(params.setParam("port_grid_y", "3"));
    EXPECT_TRUE(params.setParam("rotation_samples", "24"));
    EXPECT_TRUE(params.setParam("beam_width", "64"));
    params.setParam("order_search", "greedy");  // refused with an error: the value stays
    EXPECT_EQ(example.planner->getOrderSearch(), "auto");
    EXPECT_TRUE(params.setParam("order_search", "beam"));
    ASSERT_EQ(example.planner->solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const Plan &plan = example.planner->getPlan();
    EXPECT_EQ(plan.order.size(), 10u);
    EXPECT_EQ(plan.punctures, 1);
    EXPECT_TRUE(example.replaySolutionPath().ok);
    replay::World world = replay::worldFromProblemFile(examplePath("seed_cloud_10.json"));
    world.spheres.clear();
    const replay::Report report = replayLibraryPlan(plan, world);
    EXPECT_TRUE(report.ok) << report.summary();
    EXPECT_TRUE(params.setParam("order_search", "exhaustive"));  // more than 8 targets: refused at solve
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::INVALID_GOAL);
}

TEST(MultiTargetInsertionPlanner, UsesStartStatesAsPortsWithoutAPortRegion)
{
    OmplExample example("paper_example1.json");
    example.planner->clearPortRegion();
    Problem small = example.problem;
    small.ports = PortGrid{0.5, 0.6, 0.4, 0.5, 0.0, 3, 3};
    for (std::size_t p = 0; p < small.ports.size(); ++p)
    {
        ob::ScopedState<> start(example.space);
        // Any orientation: the first arc fixes the heading.
        NeedleStateSpace::setTipFrame(start.get(), TipFrame(small.ports.port(p), {0, 1, 0}, {1, 0, 0}));
        example.pdef->addStartState(start);
    }
    ASSERT_EQ(example.planner->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(example.planner->getPlan()), planToJson(solveProblem(small, 2).plan));
    EXPECT_TRUE(example.replaySolutionPath().ok);
}

TEST(MultiTargetInsertionPlanner, RefusesWhatItCannotPlan)
{
    OmplExample example("paper_example1.json");
    struct OtherGoal : ob::GoalRegion
    {
        using ob::GoalRegion::GoalRegion;
        double distanceGoal(const ob::State *) const override
        {
            return 1.0;
        }
    };
    example.pdef->setGoal(std::make_shared<OtherGoal>(example.si));
    example.planner->clear();
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);

    example.pdef->setGoal(std::make_shared<MultiTargetGoal>(
        example.si, std::vector<Eigen::Vector3d>{{0.3, 0.3, 1.0}, {0.3, 0.3, 1.0}}, 0.0));
    example.planner->clear();
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::INVALID_GOAL);

    // A GoalState asks for an orientation at the end, a GoalStates for any one of its states.
    ob::ScopedState<> goalState(example.si);
    goalState.random();
    example.pdef->setGoalState(goalState, 0.01);
    example.planner->clear();
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
    auto states = std::make_shared<ob::GoalStates>(example.si);
    states->addState(goalState);
    example.pdef->setGoal(states);
    example.planner->clear();
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);

    // A target beyond the tissue (the space's bounds), or on the skin side of the ports.
    example.planner->setPortRegion(PortGrid{0.0, 0.1, 0.0, 0.1, 0.0, 3, 3});
    for (const Eigen::Vector3d &target : {Eigen::Vector3d(0.5, 0.5, 2.5), Eigen::Vector3d(0.5, 0.5, 0.0)})
    {
        example.pdef->setGoal(std::make_shared<MultiTargetGoal>(example.si, std::vector<Eigen::Vector3d>{target}, 0.0));
        example.planner->clear();
        EXPECT_EQ(example.planner->solve(10.0), ob::PlannerStatus::INVALID_GOAL) << target.transpose();
    }

    // Without a port region the start states are the ports: one outside the bounds is refused.
    example.pdef->setGoal(
        std::make_shared<MultiTargetGoal>(example.si, std::vector<Eigen::Vector3d>{{0.5, 0.5, 1.5}}, 0.0));
    example.planner->clearPortRegion();
    ob::ScopedState<> outside(example.si);
    outside.random();
    outside[0] = 5.0;
    example.pdef->clearStartStates();
    example.pdef->addStartState(outside);
    EXPECT_EQ(example.planner->solve(1.0), ob::PlannerStatus::INVALID_START);

    // A valid problem without a plan (a checker that refuses everything deeper than 0.9):
    // every port searched, no plan, a reason.
    OmplExample walled("paper_example1.json",
                       [](const ob::State *state) { return state->as<ob::SE3StateSpace::StateType>()->getZ() < 0.9; });
    walled.planner->setPortRegion(PortGrid{0.0, 0.1, 0.0, 0.1, 0.0, 3, 3});
    EXPECT_EQ(walled.planner->solve(10.0), ob::PlannerStatus::ABORT);
    EXPECT_FALSE(walled.planner->getPlan().feasible);
    EXPECT_FALSE(walled.planner->getPlan().reason.empty());

    auto plain = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds bounds(3);
    bounds.setLow(0);
    bounds.setHigh(1);
    plain->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(plain);
    si->setup();
    MultiTargetInsertionPlanner wrong(si);
    EXPECT_THROW(wrong.setup(), ompl::Exception);
}

TEST(ProblemSetup, BoundsAreTheTissueOrThePortsAndTargetsGrownByTwoRadii)
{
    Problem problem = readProblemFile(examplePath("paper_example1.json"));
    const auto withTissue = makeNeedleStateSpace(problem);
    EXPECT_EQ(withTissue->getBounds().high[2], 2.0);
    EXPECT_EQ(withTissue->getRadius(), 1.5);
    problem.tissue.reset();
    const ob::RealVectorBounds bounds = makeNeedleStateSpace(problem)->getBounds();
    EXPECT_DOUBLE_EQ(bounds.low[0], -3.0);            // ports from x = 0, minus 2R
    EXPECT_DOUBLE_EQ(bounds.high[2], 1.6 + 3.0);      // the deepest target plus 2R
    EXPECT_DOUBLE_EQ(bounds.low[2], -3.0);            // the skin minus 2R
}
