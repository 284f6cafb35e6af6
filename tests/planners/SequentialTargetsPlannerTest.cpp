// The RRT-style baselines: a stock OMPL planner, extended to several targets through one
// puncture by SequentialTargetsPlanner. With control::EST on the needle's control formulation it
// reaches both targets of a small problem; each branch starts on the channel the needle can
// retract along, ends within the tolerance of its target, and the controls of the damage agree
// with the lengths of the tip path.
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/SequentialTargetsPlanner.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/OmplSetup.h"
#include "support/PathReplay.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/RandomNumbers.h>

using namespace needleplan;
namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

TEST(SequentialTargetsPlanner, ExtendsAStockControlPlannerToTwoTargetsThroughOnePuncture)
{
    testing_support::quietOmpl();
    ompl::RNG::setSeed(11);
    auto space =
        testing_support::needleSpace(1.5, false, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
    const oc::SpaceInformationPtr controlSi = testing_support::controlSpaceInformation(space, 0.02, 25);

    const std::vector<Eigen::Vector3d> targets{{0.2, 0.1, 0.9}, {0.05, 0.25, 1.1}};
    const double tolerance = 0.05;
    auto pdef = std::make_shared<ob::ProblemDefinition>(controlSi);
    ob::ScopedState<> port(space);
    NeedleStateSpace::setTipFrame(port.get(), TipFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                                       Eigen::Vector3d::UnitX()));
    pdef->addStartState(port);
    pdef->setGoal(std::make_shared<MultiTargetGoal>(controlSi, targets, tolerance));
    SequentialTargetsPlanner planner(
        controlSi, [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::EST>(controlSi); },
        "sequential EST");
    planner.setProblemDefinition(pdef);
    planner.setup();
    std::size_t calls = 0;
    const ob::PlannerStatus status =
        planner.solve(ob::PlannerTerminationCondition([&calls] { return ++calls > 2000000; }));
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();

    ASSERT_EQ(planner.getTargetsReached(), 2u);
    std::vector<int> reached = planner.getBranchTargets();
    std::sort(reached.begin(), reached.end());
    EXPECT_EQ(reached, (std::vector<int>{0, 1}));
    double tipPath = 0.0;
    for (std::size_t b = 0; b < planner.getBranches().size(); ++b)
    {
        og::PathGeometric branch = planner.getBranches()[b];
        const Eigen::Vector3d end = NeedleStateSpace::getTipFrame(branch.getStates().back()).position();
        EXPECT_LE((end - targets[std::size_t(planner.getBranchTargets()[b])]).norm(), tolerance + 1e-12);
        for (std::size_t i = 0; i + 1 < branch.getStateCount(); ++i)
            tipPath += (NeedleStateSpace::getTipFrame(branch.getState(unsigned(i + 1))).position() -
                        NeedleStateSpace::getTipFrame(branch.getState(unsigned(i))).position()).norm();
        for (const ob::State *state : branch.getStates())
            EXPECT_TRUE(controlSi->isValid(state));
    }
    // The second branch grew from a pose of the first: the channel the needle retracts along
    // (its start has reached the first target too, so only the poses are the same).
    const og::PathGeometric &first = planner.getBranches()[0];
    bool onChannel = false;
    for (std::size_t i = 0; i < first.getStateCount(); ++i)
        onChannel = onChannel || space->ob::SE3StateSpace::equalStates(first.getState(unsigned(i)),
                                                                       planner.getBranches()[1].getState(0));
    EXPECT_TRUE(onChannel);
    // The damage is the arc length inserted, so at least the chords between the dense states.
    EXPECT_GE(planner.getTissueDamage(), tipPath - 1e-9);
    EXPECT_LE(planner.getTissueDamage(), tipPath * 1.01);
    EXPECT_GT(planner.getTurns(), 0u);
    EXPECT_TRUE(pdef->hasExactSolution());
}

TEST(SequentialTargetsPlanner, AGeometricPlannersWholeMotionIsNeedleMotionsAndItsLengthTheDamage)
{
    // geometric::RRT on the needle's arc steering: each retraction back to where a branch grew
    // is a retraction along each edge, then its spin undone, so the whole motion passes the
    // arc motion validator, its length is the damage, and it replays as needle motions.
    testing_support::quietOmpl();
    ompl::RNG::setSeed(5);
    auto space =
        testing_support::needleSpace(1.5, false, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State *) { return true; });
    si->setMotionValidator(std::make_shared<ArcMotionValidator>(si));
    si->setup();
    const std::vector<Eigen::Vector3d> targets{{0.2, 0.1, 0.9}, {0.05, 0.25, 1.1}, {-0.2, 0.0, 0.7}};
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> port(space);
    NeedleStateSpace::setTipFrame(
        port.get(), TipFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
    pdef->addStartState(port);
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, targets, 0.05));
    SequentialTargetsPlanner planner(
        si,
        [](const ob::SpaceInformationPtr &inner) {
            auto rrt = std::make_shared<og::RRT>(inner);
            rrt->setRange(0.4);
            rrt->setGoalBias(0.1);
            return rrt;
        },
        "sequential RRT");
    planner.setProblemDefinition(pdef);
    planner.setup();
    ASSERT_EQ(planner.solve(30.0), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(planner.getTargetsReached(), 3u);
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    EXPECT_TRUE(path->check());
    EXPECT_NEAR(path->length(), planner.getTissueDamage(), 1e-9 * planner.getTissueDamage());

    std::vector<testing_support::Pose> poses;
    for (const ob::State *state : path->getStates())
    {
        const TipFrame frame = NeedleStateSpace::getTipFrame(state);
        poses.push_back({frame.position(), frame.heading(), frame.bevel()});
    }
    // The replay checks the motions (its targets are exact; these are met within 0.05).
    const testing_support::PathReport report =
        testing_support::replayPath(poses, 1.5, {}, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
    EXPECT_TRUE(report.ok) << report.failures;
    EXPECT_NEAR(report.inserted, planner.getTissueDamage(), 1e-9 * planner.getTissueDamage());
    for (const Eigen::Vector3d &target : targets)
        EXPECT_TRUE(std::any_of(poses.begin(), poses.end(), [&target](const testing_support::Pose &pose) {
            return (pose.p - target).norm() <= 0.05 + 1e-12;
        })) << target.transpose();
    EXPECT_TRUE(pdef->getGoal()->isSatisfied(path->getStates().back()));
}

TEST(SequentialTargetsPlanner, SetParamRefusesValuesOutsideTheRanges)
{
    testing_support::quietOmpl();
    auto space =
        testing_support::needleSpace(1.5, false, Eigen::Vector3d(-0.6, -0.6, 0.0), Eigen::Vector3d(0.6, 0.6, 1.5));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    SequentialTargetsPlanner planner(
        si, [](const ob::SpaceInformationPtr &inner) { return std::make_shared<og::RRT>(inner); }, "sequential RRT");
    ob::ParamSet &params = planner.params();
    EXPECT_TRUE(params.setParam("tree_starts", "8"));
    EXPECT_TRUE(params.setParam("stage_time", "2.5"));
    for (const char *bad : {"0", "-1", "100001", "4294967297", "8 "})
        EXPECT_FALSE(params.setParam("tree_starts", bad)) << bad;
    EXPECT_FALSE(params.setParam("stage_time", "-1"));
    EXPECT_EQ(planner.getTreeStarts(), 8u);
    EXPECT_EQ(planner.getStageTime(), 2.5);
}
