// The control formulation: exact propagation, its agreement with the steering function, and
// OMPL's stock control planners reaching a target on it.
#include "needleplan/geometry/Angles.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/LeakCheckPause.h"
#include "support/OmplSetup.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Geometry>
#include <functional>
#include <optional>

using namespace needleplan;
using testing_support::RandomGeometry;
namespace ob = ompl::base;
namespace oc = ompl::control;

namespace
{
    constexpr double kRadius = 1.5;

    /** Independent kinematics for one constant control: many tiny arcs (a rotation of the tip
        about the axis t x b through tip + R b, with Eigen's AngleAxis) alternated with tiny
        spins; this converges to the screw motion without sharing any of the library's code. */
    void replayControl(Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &b, double speed, double spinRate,
                       double duration)
    {
        const int steps = 4000;
        const double ds = speed * duration / steps, dspin = spinRate * duration / steps;
        for (int k = 0; k < steps; ++k)
        {
            const Eigen::Vector3d centre = p + kRadius * b;
            const Eigen::AngleAxisd bend(ds / kRadius, t.cross(b).normalized());
            p = centre + bend * (p - centre);
            t = (bend * t).normalized();
            b = (bend * b).normalized();
            b = (Eigen::AngleAxisd(dspin, t) * b).normalized();
        }
    }

    double frameGap(const TipFrame &a, const TipFrame &b)
    {
        return (a.position() - b.position()).norm() + (a.heading() - b.heading()).norm() +
               (a.bevel() - b.bevel()).norm();
    }
}  // namespace

TEST(NeedleStatePropagator, AgreesWithTheSteeringFunction)
{
    auto space =
        testing_support::needleSpace(kRadius, false, Eigen::Vector3d::Constant(-3), Eigen::Vector3d::Constant(3));
    const oc::SpaceInformationPtr si = testing_support::controlSpaceInformation(space);
    NeedleStatePropagator propagator(si);
    RandomGeometry random(41);
    ob::ScopedState<> from(space), to(space), spun(space), end(space);
    oc::Control *control = si->allocControl();
    double *u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    for (int i = 0; i < 200; ++i)
    {
        const Eigen::Vector3d heading = random.unit();
        const TipFrame start(random.point(1.0), heading, heading.cross(random.unit()));
        TipFrame moved = start;
        moved.spin(random.uniform(-3.0, 3.0));
        moved.insert(random.uniform(0.01, 5.0), kRadius);
        NeedleStateSpace::setTipFrame(from.get(), start);
        NeedleStateSpace::setTipFrame(to.get(), moved);
        const PointSteering steering = space->steer(from.get(), to.get());
        ASSERT_TRUE(steering.reaches(1e-9));
        // Spin in place for one time unit, then insert at constant speed for two.
        u[NeedleControlSpace::INSERTION_SPEED] = 0.0;
        u[NeedleControlSpace::SPIN_RATE] = steering.spin;
        propagator.propagate(from.get(), control, 1.0, spun.get());
        u[NeedleControlSpace::INSERTION_SPEED] = steering.length / 2.0;
        u[NeedleControlSpace::SPIN_RATE] = 0.0;
        propagator.propagate(spun.get(), control, 2.0, end.get());
        space->interpolate(from.get(), to.get(), 1.0, to.get());
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(end.get()), NeedleStateSpace::getTipFrame(to.get())), 1e-8);
    }
    si->freeControl(control);
}

TEST(NeedleStatePropagator, IsExactForCombinedSpinAndInsertion)
{
    auto space =
        testing_support::needleSpace(kRadius, false, Eigen::Vector3d::Constant(-3), Eigen::Vector3d::Constant(3));
    const oc::SpaceInformationPtr si = testing_support::controlSpaceInformation(space);
    NeedleStatePropagator propagator(si);
    RandomGeometry random(42);
    ob::ScopedState<> from(space), once(space), twice(space);
    oc::Control *control = si->allocControl();
    double *u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    for (int i = 0; i < 30; ++i)
    {
        const Eigen::Vector3d heading = random.unit();
        const TipFrame start(random.point(1.0), heading, heading.cross(random.unit()));
        NeedleStateSpace::setTipFrame(from.get(), start);
        u[0] = random.uniform(-1.0, 1.0);
        u[1] = random.uniform(-kPi, kPi);
        const double duration = random.uniform(0.1, 2.0);
        propagator.propagate(from.get(), control, duration, once.get());
        propagator.propagate(from.get(), control, 0.4 * duration, twice.get());
        propagator.propagate(twice.get(), control, 0.6 * duration, twice.get());
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(once.get()), NeedleStateSpace::getTipFrame(twice.get())),
                  1e-12);
        Eigen::Vector3d p = start.position(), t = start.heading(), b = start.bevel();
        replayControl(p, t, b, u[0], u[1], duration);
        EXPECT_LT((NeedleStateSpace::getTipFrame(once.get()).position() - p).norm(), 1e-3);
        EXPECT_LT((NeedleStateSpace::getTipFrame(once.get()).heading() - t).norm(), 1e-3);
    }
    si->freeControl(control);
}

namespace
{
    using PlannerFactory = std::function<ob::PlannerPtr(const oc::SpaceInformationPtr &)>;

    struct NamedPlanner
    {
        const char *name;
        PlannerFactory make;
        std::size_t iterations{200000};  // a budget that does not depend on the machine's speed
        bool leaksInOmpl{false};  // OMPL 1.5.2's control::SST does not free the motions it prunes
    };

    class StockControlPlanner : public ::testing::TestWithParam<NamedPlanner>
    {
    };
}  // namespace

TEST_P(StockControlPlanner, ReachesASingleTarget)
{
    testing_support::quietOmpl();
    ompl::RNG::setSeed(7);
    auto space = testing_support::needleSpace(kRadius, false, Eigen::Vector3d(-0.6, -0.6, 0.0),
                                              Eigen::Vector3d(0.6, 0.6, 1.5));
    const oc::SpaceInformationPtr si = testing_support::controlSpaceInformation(space);
    const Eigen::Vector3d target(0.25, 0.15, 1.0);
    const double tolerance = 0.05;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    const TipFrame port(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    NeedleStateSpace::setTipFrame(start.get(), port);
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>{target}, tolerance));
    const ob::PlannerPtr planner = GetParam().make(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    // SST keeps improving until its budget is spent (it reports its solution only then), so it
    // gets a small one; the others stop at their first solution.
    std::optional<testing_support::LeakCheckPause> pause;
    if (GetParam().leaksInOmpl)
        pause.emplace();
    std::size_t iterations = 0;
    const std::size_t budget = GetParam().iterations;
    const ob::PlannerStatus status =
        planner->solve(ob::PlannerTerminationCondition([&iterations, budget] { return ++iterations > budget; }));
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << GetParam().name << ": " << status.asString();

    // Replay the controls independently from the port and check the tip ends on the target.
    const auto &path = *pdef->getSolutionPath()->as<oc::PathControl>();
    Eigen::Vector3d p = port.position(), t = port.heading(), b = port.bevel();
    for (std::size_t i = 0; i < path.getControlCount(); ++i)
    {
        const double *u = path.getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values;
        EXPECT_GE(u[NeedleControlSpace::INSERTION_SPEED], 0.0);
        replayControl(p, t, b, u[0], u[1], path.getControlDuration(i));
        EXPECT_GE(p.z(), -1e-3);  // stays in the tissue
    }
    EXPECT_LT((p - target).norm(), tolerance + 1e-3) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(
    OmplControlPlanners, StockControlPlanner,
    ::testing::Values(
        NamedPlanner{"RRT", [](const oc::SpaceInformationPtr &si) { return std::make_shared<oc::RRT>(si); }},
        NamedPlanner{"SST", [](const oc::SpaceInformationPtr &si) { return std::make_shared<oc::SST>(si); }, 1500,
                     true},
        NamedPlanner{"KPIECE1", [](const oc::SpaceInformationPtr &si) { return std::make_shared<oc::KPIECE1>(si); }},
        NamedPlanner{"EST", [](const oc::SpaceInformationPtr &si) { return std::make_shared<oc::EST>(si); }},
        NamedPlanner{"PDST", [](const oc::SpaceInformationPtr &si) { return std::make_shared<oc::PDST>(si); }}),
    [](const ::testing::TestParamInfo<NamedPlanner> &info) { return std::string(info.param.name); });
