// The OMPL validity adapters: a state validity checker with clearance, a motion validator along
// the steering arc, and both used by the multi-target planner and by a stock geometric RRT.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/statespaces/EnvironmentValidityChecker.h"
#include "needleplan/validity/FclArcValidator.h"
#include "support/OmplSetup.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/RandomNumbers.h>

using namespace needleplan;
using testing_support::examplePath;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    std::shared_ptr<ObstacleEnvironment> sphereWorld(const std::vector<Sphere> &spheres)
    {
        return std::make_shared<ObstacleEnvironment>(spheres, std::vector<AlignedBox>{}, std::vector<TriangleMesh>{});
    }

    /** Independent check of one RRT edge: the circle (or line) tangent to the heading at a
        through b's position, sampled with its own formula, clears the sphere; b's heading is the
        circle's tangent there. Returns the least sampled clearance. */
    double edgeClearance(const TipFrame &a, const TipFrame &b, const Sphere &sphere)
    {
        const Eigen::Vector3d d = b.position() - a.position();
        const double along = d.dot(a.heading());
        const Eigen::Vector3d across = d - along * a.heading();
        const double h = across.norm();
        const double kappa = 2.0 * h / d.squaredNorm();
        const Eigen::Vector3d n = h > 1e-12 ? Eigen::Vector3d(across / h) : a.bevel();
        const double length = kappa > 1e-12 ? 2.0 * std::atan2(h, along) / kappa : d.norm();
        double least = 1e300;
        for (int i = 0; i <= 2000; ++i)
        {
            const double s = length * i / 2000.0;
            const Eigen::Vector3d p = kappa > 1e-12
                                          ? Eigen::Vector3d(a.position() + std::sin(kappa * s) / kappa * a.heading() +
                                                            (1 - std::cos(kappa * s)) / kappa * n)
                                          : Eigen::Vector3d(a.position() + s * a.heading());
            least = std::min(least, (p - sphere.center).norm() - sphere.radius);
        }
        const Eigen::Vector3d tangent = kappa > 1e-12 ? Eigen::Vector3d(std::cos(kappa * length) * a.heading() +
                                                                        std::sin(kappa * length) * n)
                                                      : a.heading();
        EXPECT_LT((tangent - b.heading()).norm(), 1e-6) << "the edge is not one spin and one arc";
        return least;
    }
}  // namespace

TEST(OmplValidity, ExampleTwoThroughOmplWithFclCheckersGivesTheCliPlan)
{
    testing_support::quietOmpl();
    const Problem problem = readProblemFile(examplePath("paper_example2.json"));
    auto si = std::make_shared<ob::SpaceInformation>(makeNeedleStateSpace(problem));
    auto environment = sphereWorld(problem.spheres);
    si->setStateValidityChecker(std::make_shared<EnvironmentValidityChecker>(si, environment, 0.0, problem.ports.z));
    si->setMotionValidator(
        std::make_shared<ArcMotionValidator>(si, std::make_shared<FclArcValidator>(environment, 0.0, 1e-4)));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    MultiTargetInsertionPlanner planner(si);
    planner.setProblemDefinition(pdef);
    applyProblem(problem, *pdef, planner);
    planner.setThreads(2);
    ASSERT_EQ(planner.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
    const Solution cli = solveProblem(problem, 2);
    EXPECT_EQ(planner.getPlan().order, cli.plan.order);
    EXPECT_NEAR(planner.getPlan().tissueDamage, cli.plan.tissueDamage, 1e-9);
    const replay::Report report = testing_support::replayLibraryPlan(
        planner.getPlan(), replay::worldFromProblemFile(examplePath("paper_example2.json")));
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST(OmplValidity, ClearanceIsTheDistanceFromTheNeedleToTheNearestObstacle)
{
    auto space = testing_support::needleSpace(1.0, false, Eigen::Vector3d::Constant(-2), Eigen::Vector3d::Constant(2));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    const Sphere sphere{Eigen::Vector3d(0.5, 0.0, 1.0), 0.2};
    EnvironmentValidityChecker checker(si, sphereWorld({sphere}), 0.01, 0.0);
    ob::ScopedState<> state(space);
    for (double x : {-1.0, 0.0, 0.2, 0.28, 0.5})
    {
        NeedleStateSpace::setTipFrame(state.get(), TipFrame({x, 0.0, 1.0}, {0, 0, 1}, {1, 0, 0}));
        const double exact = std::max(0.0, std::abs(x - 0.5) - 0.2 - 0.01);
        EXPECT_NEAR(checker.clearance(state.get()), exact, 1e-6) << x;
        EXPECT_EQ(checker.isValid(state.get()), exact > 0.0) << x;
    }
    NeedleStateSpace::setTipFrame(state.get(), TipFrame({-1.0, 0.0, -0.5}, {0, 0, 1}, {1, 0, 0}));
    EXPECT_FALSE(checker.isValid(state.get()));  // above the skin
}

TEST(OmplValidity, TheMotionValidatorChecksTheArcAndFindsTheLastValidState)
{
    auto space = testing_support::needleSpace(1.0, false, Eigen::Vector3d::Constant(-3), Eigen::Vector3d::Constant(3));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto environment = sphereWorld({{Eigen::Vector3d(1.0, 0.0, 1.0), 0.1}});
    si->setStateValidityChecker(std::make_shared<EnvironmentValidityChecker>(si, environment));
    auto validator =
        std::make_shared<ArcMotionValidator>(si, std::make_shared<FclArcValidator>(environment, 0.0, 1e-4));
    si->setMotionValidator(validator);
    si->setup();
    // From the origin heading +z with the bevel +x, the unit circle passes (1, 0, 1) at a
    // quarter turn: a motion to (2, 0, 0) (half a turn) crosses the sphere, one to the point
    // at 30 degrees does not.
    ob::ScopedState<> from(space), through(space), before(space), last(space);
    NeedleStateSpace::setTipFrame(from.get(), TipFrame({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));
    NeedleStateSpace::setTipFrame(through.get(), TipFrame({2, 0, 0}, {0, 0, -1}, {-1, 0, 0}));
    NeedleStateSpace::setTipFrame(before.get(),
                                  TipFrame({1 - std::cos(0.5), 0, std::sin(0.5)}, {std::sin(0.5), 0, std::cos(0.5)},
                                           {std::cos(0.5), 0, -std::sin(0.5)}));
    EXPECT_TRUE(validator->checkMotion(from.get(), before.get()));
    std::pair<ob::State *, double> lastValid{last.get(), 0.0};
    EXPECT_FALSE(validator->checkMotion(from.get(), through.get(), lastValid));
    EXPECT_GT(lastValid.second, 0.3);
    EXPECT_LT(lastValid.second, 0.5);
    EXPECT_TRUE(si->isValid(last.get()));
    EXPECT_TRUE(validator->checkMotion(from.get(), last.get()));
}

TEST(OmplValidity, AStockGeometricRrtSteersAroundASphereAlongExecutableArcs)
{
    testing_support::quietOmpl();
    ompl::RNG::setSeed(3);
    auto space =
        testing_support::needleSpace(0.8, true, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    const Sphere sphere{Eigen::Vector3d(0.0, 0.0, 0.6), 0.15};  // right on the straight line
    auto environment = sphereWorld({sphere});
    si->setStateValidityChecker(std::make_shared<EnvironmentValidityChecker>(si, environment, 0.0, 0.0));
    si->setMotionValidator(
        std::make_shared<ArcMotionValidator>(si, std::make_shared<FclArcValidator>(environment, 0.0, 1e-4)));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    NeedleStateSpace::setTipFrame(start.get(), TipFrame({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));
    pdef->addStartState(start);
    const Eigen::Vector3d target(0.0, 0.05, 1.2);
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>{target}, 0.02));
    auto rrt = std::make_shared<og::RRT>(si);
    rrt->setRange(0.5);
    rrt->setGoalBias(0.2);
    rrt->setProblemDefinition(pdef);
    rrt->setup();
    // A budget of iterations (RRT asks the condition once per iteration), not of seconds: the
    // outcome must not depend on the machine's speed or on a sanitizer build's. The seeded RRT
    // needs about 40000 here.
    std::size_t iterations = 0;
    const ob::PlannerTerminationCondition budget([&iterations] { return ++iterations > 400000; });
    ASSERT_EQ(rrt->solve(budget), ob::PlannerStatus::EXACT_SOLUTION);
    const auto &states = pdef->getSolutionPath()->as<og::PathGeometric>()->getStates();
    for (std::size_t i = 1; i < states.size(); ++i)
        EXPECT_GT(edgeClearance(NeedleStateSpace::getTipFrame(states[i - 1]), NeedleStateSpace::getTipFrame(states[i]),
                                sphere),
                  0.0)
            << "edge " << i;
    EXPECT_LT((NeedleStateSpace::getTipFrame(states.back()).position() - target).norm(), 0.02 + 1e-9);
}
