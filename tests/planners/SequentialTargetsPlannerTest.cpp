// The RRT-style baselines: a stock OMPL planner, extended to several targets through one
// puncture by SequentialTargetsPlanner. With control::EST on the needle's control formulation it
// reaches both targets of a small problem; each branch starts on the channel the needle can
// retract along, ends within the tolerance of its target, and the controls of the damage agree
// with the lengths of the tip path.
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/SequentialTargetsPlanner.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/OmplSetup.h"

#include <gtest/gtest.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/geometric/PathGeometric.h>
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
