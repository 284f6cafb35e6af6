// Bounded curvature (needle.steering = bounded_curvature) through OMPL: the multi-target planner
// in a SimpleSetup over the duty-cycled space makeNeedleStateSpace() builds, OMPL's simplifier
// on its path, the planner's steering parameter, a stock geometric RRT on the duty-cycled space,
// and the control formulation's curvature-fraction control. Every plan is replayed by
// tests/support/Replay.h and every path by tests/support/PathReplay.h in its duty-cycled mode.
#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/planners/TissueDamageObjective.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/validity/ProblemArcValidator.h"
#include "support/OmplSetup.h"
#include "support/PathReplay.h"
#include "support/PlanChecks.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

using namespace needleplan;
using testing_support::examplePath;
namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

namespace
{
    /** The tip poses of \e path read straight from the SE(3) states (rotation column 2 is the
        heading, column 0 the bevel: NeedleStateSpace's documented convention). */
    std::vector<testing_support::Pose> tipPoses(const og::PathGeometric &path)
    {
        std::vector<testing_support::Pose> poses;
        poses.reserve(path.getStateCount());
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const auto &se3 = *path.getState(unsigned(i))->as<ob::SE3StateSpace::StateType>();
            const ob::SO3StateSpace::StateType &q = se3.rotation();
            const Eigen::Matrix3d rotation = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
            poses.push_back({Eigen::Vector3d(se3.getX(), se3.getY(), se3.getZ()), rotation.col(2), rotation.col(0)});
        }
        return poses;
    }

    /** PathReplay of \e path for a duty-cycled needle of radius \e radius in the box [lo, hi]. */
    testing_support::PathReport replayDutyCycled(const og::PathGeometric &path, double radius,
                                                 const std::vector<Eigen::Vector3d> &targets,
                                                 const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
    {
        testing_support::PathReplayOptions options;
        options.dutyCycled = true;
        return testing_support::replayPath(tipPoses(path), radius, targets, lo, hi, options);
    }

    /** Example 1 with bounded curvature on an 11 x 11 grid and 36 first arcs per port. */
    Problem boundedExampleOne()
    {
        Problem problem = readProblemFile(examplePath("paper_example1.json"));
        problem.steering = Steering::BoundedCurvature;
        problem.ports.nx = problem.ports.ny = 11;
        problem.rotationSamples = 36;
        return problem;
    }

    /** Three targets among six spheres, bounded curvature, on a 7 x 7 grid. */
    Problem boundedRandomWithSpheres(std::uint64_t seed)
    {
        RandomProblemSpec spec;
        spec.targets = 3;
        spec.spheres = 6;
        spec.seed = seed;
        spec.ports = PortGrid{0.0, 1.0, 0.0, 1.0, 0.0, 7, 7};
        spec.rotationSamples = 36;
        Problem problem = randomProblem(spec);
        problem.steering = Steering::BoundedCurvature;
        return problem;
    }

    /** A SimpleSetup over makeNeedleStateSpace(problem), the problem's own arc checks (skin,
        tissue box, spheres in closed form) as the motion validator, the multi-target planner
        with applyProblem, and the goal set as a SimpleSetup user sets it. */
    struct BoundedPipeline
    {
        Problem problem;
        og::SimpleSetup ss;
        std::shared_ptr<MultiTargetInsertionPlanner> planner;

        explicit BoundedPipeline(Problem p) : problem(std::move(p)), ss(makeNeedleStateSpace(problem))
        {
            testing_support::quietOmpl();
            const ob::SpaceInformationPtr si = ss.getSpaceInformation();
            ss.setStateValidityChecker([](const ob::State *) { return true; });  // motions are checked whole
            si->setMotionValidator(std::make_shared<ArcMotionValidator>(si, makeArcValidator(problem)));
            planner = std::make_shared<MultiTargetInsertionPlanner>(si);
            ss.setPlanner(planner);
            applyProblem(problem, *ss.getProblemDefinition(), *planner);
            ss.setGoal(ss.getProblemDefinition()->getGoal());  // OMPL 1.5.2 builds its simplifier here
            planner->setThreads(2);
        }

        /** Solves to the end of the grid and returns the plan. */
        Plan solve()
        {
            EXPECT_TRUE(ss.getStateSpace()->as<NeedleStateSpace>()->isDutyCycled());
            EXPECT_EQ(planner->getSteering(), "bounded_curvature");  // applyProblem passed it on
            EXPECT_EQ(ss.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
            EXPECT_EQ(planner->getPortsSearched(), problem.ports.size());
            return planner->getPlan();
        }

        std::vector<Eigen::Vector3d> targetsInPlanOrder() const
        {
            std::vector<Eigen::Vector3d> ordered;
            for (int target : planner->getPlan().order)
                ordered.push_back(problem.targets.at(std::size_t(target - 1)));
            return ordered;
        }

        double cost(const og::PathGeometric &path) const
        {
            return path.cost(ss.getOptimizationObjective()).value();
        }

        /** The independent replay of \e path: needle motions of a duty-cycled needle only, every
            target in the plan's order to 1e-9 R, inside the tissue, the goal satisfied at its
            end, and no state inside a sphere. */
        testing_support::PathReport replay(const og::PathGeometric &path, const std::string &what) const
        {
            const testing_support::PathReport report = replayDutyCycled(
                path, problem.radius, targetsInPlanOrder(), problem.tissue->min, problem.tissue->max);
            EXPECT_TRUE(report.ok) << what << ":\n" << report.failures;
            EXPECT_TRUE(ss.getGoal()->isSatisfied(path.getState(unsigned(path.getStateCount() - 1)))) << what;
            for (const testing_support::Pose &pose : tipPoses(path))
                for (const Sphere &sphere : problem.spheres)
                    EXPECT_GE((pose.p - sphere.center).norm(), sphere.radius + 0.5 * problem.needleDiameter) << what;
            return report;
        }
    };

    struct BoundedCase
    {
        std::string name;
        std::function<Problem()> problem;
        bool straightPieceExpected;  // a straight piece of real length (not round-off) in the plan
    };

    std::ostream &operator<<(std::ostream &out, const BoundedCase &c)
    {
        return out << c.name;
    }

    class BoundedCurvaturePipeline : public testing::TestWithParam<BoundedCase>
    {
    };

    /** The longest straight insert of \e plan (0 without one). */
    double longestStraightInsert(const Plan &plan)
    {
        double longest = 0.0;
        for (const PlanStep &step : plan.steps)
            if (step.action == PlanStep::Action::Insert && step.curvature && *step.curvature == 0.0)
                longest = std::max(longest, step.value);
        return longest;
    }

    /** The tip of a duty-cycled needle of radius \e radius moved by one constant control
        (speed, spin rate, curvature fraction) for \e duration, by its own kinematics: many tiny
        pieces of curvature fraction / R (p += sin(k ds)/k t + (1 - cos(k ds))/k b, straight when
        k = 0), each followed by a tiny spin about the heading. */
    void replayDutyCycledControl(Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &b, double radius,
                                 const double *u, double duration)
    {
        const int steps = 4000;
        const double ds = u[0] * duration / steps, dspin = u[1] * duration / steps, k = u[2] / radius;
        const double angle = k * ds;
        const double along = std::abs(angle) < 1e-12 ? ds : std::sin(angle) / k;
        const double aside = std::abs(angle) < 1e-12 ? 0.0 : (1.0 - std::cos(angle)) / k;
        for (int step = 0; step < steps; ++step)
        {
            p += along * t + aside * b;
            const Eigen::Vector3d heading = std::cos(angle) * t + std::sin(angle) * b;
            b = (std::cos(angle) * b - std::sin(angle) * t).normalized();
            t = heading.normalized();
            b = (Eigen::AngleAxisd(dspin, t) * b).normalized();
        }
    }

    const TipFrame kPort(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    const Eigen::Vector3d kLow(-0.6, -0.6, 0.0), kHigh(0.6, 0.6, 1.5);
}  // namespace

// PathReplay's duty-cycled mode on hand-built poses (its own maths, Eigen only): an arc then a
// straight piece and a straight retraction pass, with their lengths; near misses do not, and the
// constant-curvature mode refuses the straight pieces.
TEST(BoundedCurvaturePathReplay, AcceptsArcThenStraightAndStraightRetractionsOnly)
{
    const double radius = 1.5, theta = 0.4, straight = 0.3;
    const Eigen::Vector3d t = Eigen::Vector3d::UnitZ(), b = Eigen::Vector3d::UnitX(), n = Eigen::Vector3d::UnitY();
    const testing_support::Pose port{Eigen::Vector3d::Zero(), t, b};
    // Spin to n, the arc of radius R bending towards n by theta, then straight along its end heading.
    const Eigen::Vector3d heading = std::cos(theta) * t + std::sin(theta) * n;
    const Eigen::Vector3d arcEnd = radius * std::sin(theta) * t + radius * (1.0 - std::cos(theta)) * n;
    const testing_support::Pose cs{arcEnd + straight * heading, heading, std::cos(theta) * n - std::sin(theta) * t};
    const testing_support::Pose back{cs.p - 0.1 * heading, heading, cs.b};  // straight back by 0.1
    const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-5), hi = Eigen::Vector3d::Constant(5);
    testing_support::PathReplayOptions duty;
    duty.dutyCycled = true;
    // No targets: each check below is about the motions alone.
    auto run = [&](const std::vector<testing_support::Pose> &poses, const testing_support::PathReplayOptions &o) {
        return testing_support::replayPath(poses, radius, {}, lo, hi, o);
    };

    const testing_support::PathReport good =
        testing_support::replayPath({port, cs, back}, radius, {cs.p}, lo, hi, duty);
    EXPECT_TRUE(good.ok) << good.failures;
    EXPECT_EQ(good.targetsReached, 1u);
    EXPECT_NEAR(good.inserted, radius * theta + straight, 1e-12);
    EXPECT_NEAR(good.retracted, 0.1, 1e-12);
    EXPECT_EQ(good.spins, 1);  // the spin to n before the arc
    // Straight ahead from the port: a zero-length arc, no spin.
    const testing_support::PathReport line = run({port, {0.7 * t, t, b}}, duty);
    EXPECT_TRUE(line.ok) << line.failures;
    EXPECT_NEAR(line.inserted, 0.7, 1e-12);
    EXPECT_EQ(line.spins, 0);
    // The same steps without duty cycling: the straight pieces are no needle motion.
    EXPECT_FALSE(run({port, cs}, {}).ok);
    EXPECT_FALSE(run({port, cs, back}, {}).ok);
    const testing_support::PathReport arcOnly = run({port, {arcEnd, heading, cs.b}, back}, {});
    EXPECT_FALSE(arcOnly.ok);  // the arc passes, the straight piece after it does not
    EXPECT_EQ(arcOnly.failures.find("pose 1"), std::string::npos) << arcOnly.failures;

    // Near misses.
    testing_support::Pose tilted = cs;  // the heading out of the arc's plane by 1e-6
    tilted.t = (cs.t + 1e-6 * b).normalized();
    tilted.b = (cs.b - cs.b.dot(tilted.t) * tilted.t).normalized();
    EXPECT_FALSE(run({port, tilted}, duty).ok);
    testing_support::Pose aside = cs;  // the position off the straight piece by 1e-7
    aside.p += 1e-7 * b;
    EXPECT_FALSE(run({port, aside}, duty).ok);
    testing_support::Pose early = cs;  // the straight piece run backwards
    early.p = arcEnd - 0.05 * heading;
    EXPECT_FALSE(run({port, early}, duty).ok);
    testing_support::Pose spunBack = back;  // a straight retraction must keep the bevel
    spunBack.b = heading.cross(cs.b);
    EXPECT_FALSE(run({port, cs, spunBack}, duty).ok);
    testing_support::Pose offLine = back;  // and stay on the heading line
    offLine.p += 1e-7 * heading.cross(cs.b);
    EXPECT_FALSE(run({port, cs, offLine}, duty).ok);
}

// With bounded curvature the planner, in a SimpleSetup over makeNeedleStateSpace(), plans the
// CLI's plan; the plan replays, and its OMPL path is made of the duty-cycled needle's motions and
// keeps every target, in order, through OMPL's simplifier (damage measured by the replay).
TEST_P(BoundedCurvaturePipeline, PlansTheClisPlanAndItsPathReplaysBeforeAndAfterSimplification)
{
    BoundedPipeline pipeline(GetParam().problem());
    const Problem &problem = pipeline.problem;
    const Plan plan = pipeline.solve();
    ASSERT_TRUE(plan.feasible) << plan.reason;

    // The plan document replays in the problem's own world (bounded steering, the spheres).
    const replay::World world = testing_support::worldOf(problem);
    ASSERT_EQ(world.steering, "bounded_curvature");
    ASSERT_EQ(world.spheres.size(), problem.spheres.size());
    const replay::Report library = testing_support::replayLibraryPlan(plan, world);
    EXPECT_TRUE(library.ok) << library.summary();
    EXPECT_NEAR(library.tissueDamage, plan.tissueDamage, 1e-9);
    // It is the CLI's plan, and never worse than the paper's arcs on the same grid.
    EXPECT_EQ(planToJson(plan), planToJson(solveProblem(problem, 2).plan));
    Problem constant = problem;
    constant.steering = Steering::ConstantCurvature;
    const Plan arcsOnly = solveProblem(constant, 2).plan;
    ASSERT_TRUE(arcsOnly.feasible);
    EXPECT_LE(plan.tissueDamage, arcsOnly.tissueDamage + 1e-9);
    if (GetParam().straightPieceExpected)
    {
        // The test exercises straight pieces: one of real length, and it pays.
        EXPECT_GT(longestStraightInsert(plan), 1e-3 * problem.radius) << planToJson(plan);
        EXPECT_LT(plan.tissueDamage, arcsOnly.tissueDamage - 1e-6);
    }

    const og::PathGeometric before = pipeline.ss.getSolutionPath();
    const testing_support::PathReport path = pipeline.replay(before, "the planner's path");
    EXPECT_NEAR(path.inserted, plan.tissueDamage, 1e-9);
    EXPECT_NEAR(path.retracted, plan.retractionLength, 1e-9);
    if (GetParam().straightPieceExpected)
    {
        // The constant-curvature replay refuses the straight pieces: the duty-cycled mode is needed.
        const testing_support::PathReport arcs = testing_support::replayPath(
            tipPoses(before), problem.radius, pipeline.targetsInPlanOrder(), problem.tissue->min, problem.tissue->max);
        EXPECT_FALSE(arcs.ok);
    }

    pipeline.ss.simplifySolution();
    const testing_support::PathReport after = pipeline.replay(pipeline.ss.getSolutionPath(), "after simplifySolution");
    EXPECT_LE(after.inserted, plan.tissueDamage + 1e-9);
}

// OMPL's own measures of the same path: its length (as the Benchmark records it) and its cost
// under TissueDamageObjective are the plan's damage, PathGeometric::check() holds (every step a
// motion NeedleStateSpace recognises), and the simplifier does not increase the cost.
TEST_P(BoundedCurvaturePipeline, OmplLengthCostAndCheckAgreeWithThePlanBeforeAndAfterSimplification)
{
    BoundedPipeline pipeline(GetParam().problem());
    const Plan plan = pipeline.solve();
    ASSERT_TRUE(plan.feasible) << plan.reason;
    ASSERT_TRUE(std::dynamic_pointer_cast<TissueDamageObjective>(pipeline.ss.getOptimizationObjective()));
    const og::PathGeometric before = pipeline.ss.getSolutionPath();
    EXPECT_NEAR(before.length(), plan.tissueDamage, 1e-9);
    EXPECT_NEAR(pipeline.cost(before), plan.tissueDamage, 1e-9);
    EXPECT_TRUE(before.check());
    pipeline.ss.simplifySolution();
    const og::PathGeometric &after = pipeline.ss.getSolutionPath();
    EXPECT_LT(after.getStateCount(), before.getStateCount());  // it did simplify
    const testing_support::PathReport replayed = pipeline.replay(after, "after simplifySolution");
    EXPECT_NEAR(replayed.inserted, pipeline.cost(after), 1e-9);
    EXPECT_LE(pipeline.cost(after), plan.tissueDamage + 1e-9);
    EXPECT_TRUE(after.check());
}

INSTANTIATE_TEST_SUITE_P(
    BoundedCurvatureProblems, BoundedCurvaturePipeline,
    testing::Values(BoundedCase{"ExampleOne", boundedExampleOne, false},
                    // Seed 22: the spheres bind (the plan without them is shorter) and a straight
                    // piece of 0.13 makes the plan shorter than the arcs' 2.89143.
                    BoundedCase{"RandomWithSpheres", [] { return boundedRandomWithSpheres(22); }, true}),
    [](const testing::TestParamInfo<BoundedCase> &info) { return info.param.name; });

// A regression test: before 9ba5e97 a third of these were Kind::None (the CS path back from the
// reversed tip to a point on its own circle had a straight sliver of ~1e-8 from round-off, and
// TipMotion's retraction refuses a straight piece after an arc), so the planner's bounded paths
// failed check() and their length and cost were ~200 for Example 1 (damage 3.0114).
TEST(BoundedCurvatureStateSpace, ARetractionAlongTheArcJustCutIsAMotion)
{
    testing_support::RandomGeometry random(9);
    for (int i = 0; i < 300; ++i)
    {
        const double radius = random.uniform(0.5, 3.0);
        auto space =
            testing_support::needleSpace(radius, true, Eigen::Vector3d::Constant(-20), Eigen::Vector3d::Constant(20));
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker([](const ob::State *) { return true; });
        si->setMotionValidator(std::make_shared<ArcMotionValidator>(si));
        si->setup();
        const Eigen::Vector3d heading = random.unit();
        const TipFrame from(random.point(1.0), heading, heading.cross(random.unit()).normalized());
        // Cut an arc of up to half a circle, then retract part or all of it.
        const double length = random.uniform(1e-3, 0.999 * kPi * radius);
        const double back = i % 2 == 0 ? length : random.uniform(1e-3, 1.0) * length;
        TipFrame cut = from, retracted = from;
        cut.insert(length, radius);
        retracted.insert(length - back, radius);
        ob::ScopedState<> end(space), behind(space);
        NeedleStateSpace::setTipFrame(end.get(), cut);
        NeedleStateSpace::setTipFrame(behind.get(), retracted);
        const TipMotion motion = space->motion(end.get(), behind.get());
        EXPECT_EQ(motion.kind, TipMotion::Kind::Retract) << "R = " << radius << ", L = " << length << ", back " << back;
        EXPECT_NEAR(motion.length, back, 1e-9) << i;
        EXPECT_EQ(space->distance(end.get(), behind.get()), 0.0) << i;
        EXPECT_TRUE(si->checkMotion(end.get(), behind.get())) << i;
    }
}

TEST(BoundedCurvaturePlanner, RefusesANonDutyCycledSpaceWithAbortThenSolvesOnceItIsDutyCycled)
{
    testing_support::quietOmpl();
    const Problem problem = boundedExampleOne();
    auto space = makeNeedleStateSpace(problem);
    space->setDutyCycled(false);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([](const ob::State *) { return true; });
    ss.getSpaceInformation()->setup();
    const ob::ProblemDefinitionPtr pdef = ss.getProblemDefinition();
    MultiTargetInsertionPlanner planner(ss.getSpaceInformation());
    planner.setProblemDefinition(pdef);
    applyProblem(problem, *pdef, planner);
    ASSERT_EQ(planner.getSteering(), "bounded_curvature");
    EXPECT_EQ(planner.solve(60.0), ob::PlannerStatus::ABORT);
    EXPECT_FALSE(planner.getPlan().feasible);
    EXPECT_FALSE(pdef->hasSolution());
    EXPECT_EQ(planner.getPortsSearched(), 0u);

    // The same planner, problem and space once the space is duty-cycled: the CLI's plan.
    space->setDutyCycled(true);
    ASSERT_EQ(planner.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(pdef->hasExactSolution());
    EXPECT_EQ(planToJson(planner.getPlan()), planToJson(solveProblem(problem, 1).plan));
    const replay::Report report = testing_support::replayInProblem(planner.getPlan(), problem);
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST(BoundedCurvaturePlanner, TheSteeringParameterReadsBackRefusesUnknownNamesAndDrivesTheSearch)
{
    testing_support::quietOmpl();
    const Problem bounded = boundedExampleOne();
    Problem constant = bounded;
    constant.steering = Steering::ConstantCurvature;
    auto si = std::make_shared<ob::SpaceInformation>(makeNeedleStateSpace(bounded));  // duty-cycled
    si->setStateValidityChecker([](const ob::State *) { return true; });
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    MultiTargetInsertionPlanner planner(si);
    planner.setProblemDefinition(pdef);
    EXPECT_EQ(planner.getSteering(), "constant_curvature");  // the default: the paper's arcs
    ASSERT_TRUE(planner.params().hasParam("steering"));
    EXPECT_EQ(planner.params()["steering"].getRangeSuggestion(), "constant_curvature,bounded_curvature");

    applyProblem(constant, *pdef, planner);
    EXPECT_EQ(planner.getSteering(), "constant_curvature");
    EXPECT_TRUE(planner.params().setParam("steering", "bounded_curvature"));
    EXPECT_EQ(planner.getSteering(), "bounded_curvature");
    EXPECT_EQ(planner.getSearchSettings().steering, Steering::BoundedCurvature);
    std::string value;
    ASSERT_TRUE(planner.params().getParam("steering", value));
    EXPECT_EQ(value, "bounded_curvature");
    for (const char *unknown : {"duty_cycled", "Bounded_Curvature", "", "constant_curvature "})
    {
        EXPECT_FALSE(planner.params().setParam("steering", unknown)) << "'" << unknown << "'";
        EXPECT_EQ(planner.getSteering(), "bounded_curvature") << "'" << unknown << "'";
        EXPECT_THROW(planner.setSteering(unknown), std::invalid_argument) << "'" << unknown << "'";
        EXPECT_EQ(planner.getSteering(), "bounded_curvature") << "'" << unknown << "'";
    }

    // The parameter set after applyProblem is what the search uses: the bounded problem's plan.
    ASSERT_EQ(planner.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planToJson(planner.getPlan()), planToJson(solveProblem(bounded, 1).plan));
    const replay::Report boundedReplay = testing_support::replayInProblem(planner.getPlan(), bounded);
    EXPECT_TRUE(boundedReplay.ok) << boundedReplay.summary();
    // And back: a changed parameter is a new search, with the paper's arcs.
    EXPECT_TRUE(planner.params().setParam("steering", "constant_curvature"));
    EXPECT_EQ(planner.getSteering(), "constant_curvature");
    ASSERT_EQ(planner.solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
    const Plan arcs = planner.getPlan();
    EXPECT_EQ(planToJson(arcs), planToJson(solveProblem(constant, 1).plan));
    for (const PlanStep &step : arcs.steps)
        EXPECT_FALSE(step.curvature.has_value());  // every step an arc of radius R
    const replay::Report arcsReplay = testing_support::replayInProblem(arcs, constant);
    EXPECT_TRUE(arcsReplay.ok) << arcsReplay.summary();
}

// A stock RRT on the duty-cycled space: its edges are the space's steering (an arc then a
// straight piece) truncated to the range; its path reaches the target and replays as motions of
// the duty-cycled needle, forward only, its length the inserted length.
TEST(BoundedCurvatureStockPlanners, AGeometricRrtOnTheDutyCycledSpaceReachesASingleTarget)
{
    testing_support::quietOmpl();
    const Eigen::Vector3d target(0.05, 0.02, 1.2);
    const double tolerance = 0.05;
    const Eigen::Vector3d low(-0.2, -0.2, 0.0), high(0.2, 0.2, 1.5);
    // RRT either finds the target within a few thousand iterations or its greedy goal-biased
    // extensions keep steering one node that cannot reach it: fresh attempts with a small budget
    // each (about 0.6 of them succeed), until three are solved and one of them used a straight
    // piece (about 0.8 of the paths in this narrow box of targets ahead do).
    int solved = 0;
    bool straightUsed = false;
    for (int attempt = 1; attempt <= 15 && (solved < 3 || !straightUsed); ++attempt)
    {
        auto space = testing_support::needleSpace(1.5, true, low, high);
        og::SimpleSetup ss(space);
        const ob::SpaceInformationPtr si = ss.getSpaceInformation();
        ss.setStateValidityChecker([](const ob::State *) { return true; });
        si->setMotionValidator(std::make_shared<ArcMotionValidator>(si));
        ss.setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>{target}, tolerance));
        const ob::PlannerStatus status = testing_support::solveWithRrt(ss, kPort, 3000);
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
            continue;
        ++solved;
        const og::PathGeometric &path = ss.getSolutionPath();
        EXPECT_TRUE(path.check()) << "attempt " << attempt;
        const testing_support::PathReport report = replayDutyCycled(path, space->getRadius(), {}, low, high);
        EXPECT_TRUE(report.ok) << "attempt " << attempt << ":\n" << report.failures;
        EXPECT_EQ(report.retracted, 0.0) << "attempt " << attempt;
        EXPECT_NEAR(report.inserted, path.length(), 1e-9) << "attempt " << attempt;
        const testing_support::Pose end = tipPoses(path).back();
        EXPECT_LE((end.p - target).norm(), tolerance + 1e-12) << "attempt " << attempt;
        EXPECT_TRUE(ss.getGoal()->isSatisfied(path.getState(unsigned(path.getStateCount() - 1))));
        // A path that is no chain of radius-R arcs used the duty-cycled steering's straight pieces.
        straightUsed =
            straightUsed || !testing_support::replayPath(tipPoses(path), space->getRadius(), {}, low, high).ok;
    }
    EXPECT_GT(solved, 0) << "the check above never ran";
    EXPECT_TRUE(straightUsed) << "no path used a straight piece";
}

TEST(BoundedCurvatureControls, ADutyCycledSpaceHasACurvatureFractionControlInZeroToOne)
{
    const auto duty = std::make_shared<NeedleControlSpace>(testing_support::needleSpace(1.5, true, kLow, kHigh));
    const auto fixed = std::make_shared<NeedleControlSpace>(testing_support::needleSpace(1.5, false, kLow, kHigh));
    ASSERT_EQ(duty->getDimension(), 3u);
    EXPECT_EQ(fixed->getDimension(), 2u);
    EXPECT_EQ(duty->getBounds().low[NeedleControlSpace::CURVATURE_FRACTION], 0.0);
    EXPECT_EQ(duty->getBounds().high[NeedleControlSpace::CURVATURE_FRACTION], 1.0);
    EXPECT_EQ(duty->getBounds().low[NeedleControlSpace::INSERTION_SPEED], fixed->getBounds().low[0]);
    EXPECT_EQ(duty->getBounds().high[NeedleControlSpace::SPIN_RATE], fixed->getBounds().high[1]);
}

// The propagator against closed forms: fraction 0 moves straight (the bevel turning with the spin
// rate), 1 along the circle of radius R, 0.5 along the circle of radius 2R, from random poses.
TEST(BoundedCurvatureControls, ThePropagatorMovesStraightOrAlongRadiusROverTheFraction)
{
    const double radius = 1.5;
    auto space =
        testing_support::needleSpace(radius, true, Eigen::Vector3d::Constant(-9), Eigen::Vector3d::Constant(9));
    const oc::SpaceInformationPtr si = testing_support::controlSpaceInformation(space);
    ASSERT_EQ(si->getControlSpace()->getDimension(), 3u);
    NeedleStatePropagator propagator(si);
    testing_support::RandomGeometry random(14);
    ob::ScopedState<> from(space), to(space);
    oc::Control *control = si->allocControl();
    double *u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    for (int i = 0; i < 100; ++i)
    {
        const Eigen::Vector3d t = random.unit();
        const Eigen::Vector3d b = t.cross(random.unit()).normalized();
        const Eigen::Vector3d p = random.point(1.0);
        NeedleStateSpace::setTipFrame(from.get(), TipFrame(p, t, b));
        const double speed = random.uniform(0.1, 1.0), duration = random.uniform(0.1, 3.0);
        const double length = speed * duration;

        // Straight, while spinning: the heading and the line stay, the bevel turns.
        const double spinRate = random.uniform(-3.0, 3.0);
        u[NeedleControlSpace::INSERTION_SPEED] = speed;
        u[NeedleControlSpace::SPIN_RATE] = spinRate;
        u[NeedleControlSpace::CURVATURE_FRACTION] = 0.0;
        propagator.propagate(from.get(), control, duration, to.get());
        TipFrame moved = NeedleStateSpace::getTipFrame(to.get());
        const double turn = spinRate * duration;
        EXPECT_LT((moved.position() - (p + length * t)).norm(), 1e-12);
        EXPECT_LT((moved.heading() - t).norm(), 1e-12);
        EXPECT_LT((moved.bevel() - (std::cos(turn) * b + std::sin(turn) * t.cross(b))).norm(), 1e-12);

        // Fractions 1 and 0.5, no spin: circles of radius R and 2R in the plane of t and b.
        for (const double fraction : {1.0, 0.5})
        {
            const double r = radius / fraction, angle = length / r;
            u[NeedleControlSpace::SPIN_RATE] = 0.0;
            u[NeedleControlSpace::CURVATURE_FRACTION] = fraction;
            propagator.propagate(from.get(), control, duration, to.get());
            moved = NeedleStateSpace::getTipFrame(to.get());
            const Eigen::Vector3d expected = p + r * std::sin(angle) * t + r * (1.0 - std::cos(angle)) * b;
            EXPECT_LT((moved.position() - expected).norm(), 1e-12) << "fraction " << fraction;
            EXPECT_LT((moved.heading() - (std::cos(angle) * t + std::sin(angle) * b)).norm(), 1e-12);
            EXPECT_LT((moved.bevel() - (std::cos(angle) * b - std::sin(angle) * t)).norm(), 1e-12);
            EXPECT_NEAR((moved.position() - (p + r * b)).norm(), r, 1e-12);  // on the circle about p + r b
        }
    }
    si->freeControl(control);
}

// A stock control planner over the three controls reaches a single target; the controls,
// replayed by independent kinematics from the port, end on it and keep to the tissue.
TEST(BoundedCurvatureControls, AStockControlRrtReachesASingleTarget)
{
    testing_support::quietOmpl();
    auto space = testing_support::needleSpace(1.5, true, kLow, kHigh);
    const oc::SpaceInformationPtr si = testing_support::controlSpaceInformation(space);
    const Eigen::Vector3d target(0.25, 0.15, 1.0);
    const double tolerance = 0.05;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    NeedleStateSpace::setTipFrame(start.get(), kPort);
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<MultiTargetGoal>(si, std::vector<Eigen::Vector3d>{target}, tolerance));
    auto planner = std::make_shared<oc::RRT>(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    std::size_t iterations = 0;
    const ob::PlannerStatus status =
        planner->solve(ob::PlannerTerminationCondition([&iterations] { return ++iterations > 200000; }));
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << status.asString();

    const auto &path = *pdef->getSolutionPath()->as<oc::PathControl>();
    Eigen::Vector3d p = kPort.position(), t = kPort.heading(), b = kPort.bevel();
    bool belowOne = false;
    for (std::size_t i = 0; i < path.getControlCount(); ++i)
    {
        const double *u = path.getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values;
        EXPECT_GE(u[NeedleControlSpace::INSERTION_SPEED], 0.0);
        EXPECT_GE(u[NeedleControlSpace::CURVATURE_FRACTION], 0.0);
        EXPECT_LE(u[NeedleControlSpace::CURVATURE_FRACTION], 1.0);
        belowOne = belowOne || u[NeedleControlSpace::CURVATURE_FRACTION] < 0.99;
        replayDutyCycledControl(p, t, b, space->getRadius(), u, path.getControlDuration(i));
        EXPECT_GE(p.z(), -1e-3);  // stays in the tissue
        const Eigen::Vector3d state = NeedleStateSpace::getTipFrame(path.getState(i + 1)).position();
        EXPECT_LT((p - state).norm(), 1e-3) << "control " << i;
    }
    EXPECT_TRUE(belowOne) << "no control used a curvature below 1/R";
    EXPECT_LT((p - target).norm(), tolerance + 1e-3);
}
