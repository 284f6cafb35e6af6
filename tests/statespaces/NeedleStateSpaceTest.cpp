// NeedleStateSpace: OMPL's sanity checks, the frame convention, and interpolation along the
// real arc, checked against the geometry core's exact motions.
#include "needleplan/Limits.h"
#include "needleplan/geometry/Angles.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/LeakCheckPause.h"
#include "support/OmplSetup.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>

#include <limits>

using namespace needleplan;
using testing_support::RandomGeometry;
namespace ob = ompl::base;

namespace
{
    double frameGap(const TipFrame &a, const TipFrame &b)
    {
        return (a.position() - b.position()).norm() + (a.heading() - b.heading()).norm() +
               (a.bevel() - b.bevel()).norm();
    }

    TipFrame randomFrame(RandomGeometry &random)
    {
        const Eigen::Vector3d heading = random.unit();
        return TipFrame(random.point(1.0), heading, heading.cross(random.unit()));
    }

    class NeedleSpaceTest : public ::testing::TestWithParam<bool>
    {
    protected:
        std::shared_ptr<NeedleStateSpace> space_ =
            testing_support::needleSpace(1.5, GetParam(), Eigen::Vector3d::Constant(-2), Eigen::Vector3d::Constant(2));
    };
}  // namespace

TEST_P(NeedleSpaceTest, PassesOmplSanityChecks)
{
    space_->setup();
    EXPECT_NO_THROW(space_->sanityChecks());
    EXPECT_FALSE(space_->isMetricSpace());
    EXPECT_FALSE(space_->hasSymmetricDistance());
    EXPECT_FALSE(space_->hasSymmetricInterpolate());
}

TEST_P(NeedleSpaceTest, EachDisabledSanityCheckReallyCannotHold)
{
    space_->setup();
    const unsigned disabled = ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC |
                              ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY |
                              ob::StateSpace::STATESPACE_DISTANCE_BOUND | ob::StateSpace::STATESPACE_INTERPOLATION;
    // OMPL's sanityChecks() leaks the states it allocated when it throws: not ours to report.
    const testing_support::LeakCheckPause pause;
    for (unsigned check :
         {ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC, ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY,
          ob::StateSpace::STATESPACE_DISTANCE_BOUND, ob::StateSpace::STATESPACE_INTERPOLATION})
    {
        // Duty-cycled, almost every pair is joined by its shortest CS path, so OMPL's random
        // pairs seldom break the bound or the triangle inequality; neither is guaranteed (a point
        // inside the horn torus is charged the fallback arc's miss and heading error).
        if (GetParam() && (check == ob::StateSpace::STATESPACE_DISTANCE_BOUND ||
                           check == ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY))
            continue;
        EXPECT_THROW(space_->StateSpace::sanityChecks(std::numeric_limits<double>::epsilon(),
                                                      std::numeric_limits<float>::epsilon(), ~disabled | check),
                     ompl::Exception)
            << "check " << check << " holds after all: enable it";
    }
}

TEST_P(NeedleSpaceTest, TipFrameRoundTripsThroughTheQuaternion)
{
    RandomGeometry random(31);
    ob::ScopedState<> state(space_);
    for (int i = 0; i < 200; ++i)
    {
        const TipFrame frame = randomFrame(random);
        NeedleStateSpace::setTipFrame(state.get(), frame);
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(state.get()), frame), 1e-14);
    }
    // The documented convention: identity rotation = heading +z, bevel +x.
    state->as<ob::SE3StateSpace::StateType>()->rotation().setIdentity();
    const TipFrame identity = NeedleStateSpace::getTipFrame(state.get());
    EXPECT_LT((identity.heading() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
    EXPECT_LT((identity.bevel() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
}

TEST_P(NeedleSpaceTest, InterpolationFollowsTheArcOfTheGeometryCore)
{
    RandomGeometry random(32);
    ob::ScopedState<> from(space_), to(space_), mid(space_), end(space_);
    for (int i = 0; i < 300; ++i)
    {
        // A reachable point: spin, then insert along radius R (reachable in both modes when
        // the sweep stays below a right angle... and always for the fixed radius).
        const TipFrame start = randomFrame(random);
        const double spin = random.uniform(-kPi + 1e-6, kPi);
        // One needle motion turns by at most half a circle (beyond, a pose on the circle is behind).
        const double sweep = random.uniform(1e-3, GetParam() ? 0.5 * kPi : kPi - 1e-3);
        TipFrame moved = start;
        moved.spin(spin);
        moved.insert(sweep * 1.5, 1.5);
        NeedleStateSpace::setTipFrame(from.get(), start);
        NeedleStateSpace::setTipFrame(to.get(), moved);
        ASSERT_TRUE(space_->reaches(from.get(), to.get()));
        EXPECT_NEAR(space_->distance(from.get(), to.get()), sweep * 1.5, 1e-8);

        space_->interpolate(from.get(), to.get(), 0.0, end.get());
        EXPECT_TRUE(space_->equalStates(end.get(), from.get()));
        space_->interpolate(from.get(), to.get(), 1.0, end.get());
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(end.get()), moved), 1e-8);

        const double t = random.uniform(0.01, 0.99);
        space_->interpolate(from.get(), to.get(), t, mid.get());
        TipFrame partial = start;
        partial.spin(spin);
        partial.insert(t * sweep * 1.5, 1.5);
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(mid.get()), partial), 1e-8);
        // Along the arc distances add up, and the rest of the way needs no further spin.
        EXPECT_NEAR(space_->distance(from.get(), mid.get()) + space_->distance(mid.get(), to.get()),
                    space_->distance(from.get(), to.get()), 1e-8);
        EXPECT_NEAR(space_->steer(mid.get(), to.get()).spin, 0.0, 1e-7);
        // Interpolating in place (overlapping memory), as OMPL's planners do.
        space_->copyState(end.get(), from.get());
        space_->interpolate(end.get(), to.get(), t, end.get());
        EXPECT_LT(frameGap(NeedleStateSpace::getTipFrame(end.get()), partial), 1e-8);
    }
}

TEST_P(NeedleSpaceTest, DistanceIsAsymmetricAndChargesTheMiss)
{
    ob::ScopedState<> a(space_), b(space_);
    NeedleStateSpace::setTipFrame(a.get(), TipFrame({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));
    NeedleStateSpace::setTipFrame(b.get(), TipFrame({0, 0, 1}, {0, 0, 1}, {1, 0, 0}));
    // Straight ahead: duty-cycled reaches it by a straight insertion; the fixed radius misses.
    EXPECT_EQ(space_->reaches(a.get(), b.get()), GetParam());
    if (GetParam())
        EXPECT_NEAR(space_->distance(a.get(), b.get()), 1.0, 1e-15);
    else
        EXPECT_GT(space_->distance(a.get(), b.get()), 1.0);
    // Behind the tip is never reached by a forward needle (a CS path would turn more than half a
    // circle); duty-cycled, going back there is a straight retraction.
    EXPECT_FALSE(space_->reaches(b.get(), a.get()));
    EXPECT_EQ(space_->motion(b.get(), a.get()).kind, GetParam() ? TipMotion::Kind::Retract : TipMotion::Kind::None);
    EXPECT_NE(space_->distance(a.get(), b.get()), space_->distance(b.get(), a.get()));
}

TEST_P(NeedleSpaceTest, AConnectionsHeadingErrorIsChargedAsALengthThatScalesWithTheRadius)
{
    // docs/ompl.md: for states no primitive joins, distance() is the connection's arc length
    // plus the miss plus R times the angle between the arrival heading and b's heading. Straight
    // ahead, duty-cycled, the connection is the straight piece of length 1 arriving along +z; b
    // heads along +x: a right angle, R pi / 2.
    ob::ScopedState<> a(space_), b(space_);
    NeedleStateSpace::setTipFrame(a.get(), TipFrame({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));
    NeedleStateSpace::setTipFrame(b.get(), TipFrame({0, 0, 1}, {1, 0, 0}, {0, 1, 0}));
    ASSERT_EQ(space_->motion(a.get(), b.get()).kind, TipMotion::Kind::None);
    if (GetParam())
        EXPECT_NEAR(space_->distance(a.get(), b.get()), 1.0 + 1.5 * 0.5 * kPi, 1e-12);
    // The same poses in a space of twice the radius and twice the size: every term is a length,
    // so the distance doubles, whether or not the needle reaches b's position.
    const auto doubled =
        testing_support::needleSpace(3.0, GetParam(), Eigen::Vector3d::Constant(-4), Eigen::Vector3d::Constant(4));
    ob::ScopedState<> a2(doubled), b2(doubled);
    RandomGeometry random(33);
    for (int i = 0; i < 100; ++i)
    {
        const TipFrame from = randomFrame(random), to = randomFrame(random);
        NeedleStateSpace::setTipFrame(a.get(), from);
        NeedleStateSpace::setTipFrame(b.get(), to);
        NeedleStateSpace::setTipFrame(a2.get(), TipFrame(2.0 * from.position(), from.heading(), from.bevel()));
        NeedleStateSpace::setTipFrame(b2.get(), TipFrame(2.0 * to.position(), to.heading(), to.bevel()));
        const double d = space_->distance(a.get(), b.get());
        EXPECT_NEAR(doubled->distance(a2.get(), b2.get()), 2.0 * d, 1e-9 * (1.0 + d)) << i;
    }
}

TEST_P(NeedleSpaceTest, StatesAtTheSamePoseWithDifferentTargetsReachedAreDifferentStates)
{
    // The reached mask is part of the state (docs/ompl.md, "Targets reached"): a planner that
    // took the pose with no target reached for the pose with every target reached would accept
    // a path that skips them.
    ob::ScopedState<> a(space_), b(space_);
    NeedleStateSpace::setTipFrame(a.get(), TipFrame({0.1, 0.2, 0.3}, {0, 0, 1}, {1, 0, 0}));
    space_->copyState(b.get(), a.get());
    EXPECT_TRUE(space_->equalStates(a.get(), b.get()));
    NeedleStateSpace::setReached(b.get(), 1);
    EXPECT_FALSE(space_->equalStates(a.get(), b.get()));
    EXPECT_FALSE(space_->equalStates(b.get(), a.get()));
    // Serialised and read back, the mask survives.
    std::vector<unsigned char> bytes(space_->getSerializationLength());
    space_->serialize(bytes.data(), b.get());
    space_->deserialize(a.get(), bytes.data());
    EXPECT_EQ(NeedleStateSpace::getReached(a.get()), 1u);
    EXPECT_TRUE(space_->equalStates(a.get(), b.get()));
}

TEST_P(NeedleSpaceTest, ATargetIsReachedWithinTheReachToleranceWhateverToleranceWasAsked)
{
    // setTargets(): each target is reached within the tolerance asked, but at least
    // getReachTolerance() (1e-9 R): a goal asked with tolerance 0 (MultiTargetGoal's usual) still
    // records a target at a state computed on it to round-off.
    const Eigen::Vector3d target(0.2, -0.1, 0.7);
    const double reach = space_->getReachTolerance();
    ASSERT_EQ(reach, limit::kReachTolerance * 1.5);
    space_->setTargets({target}, 0.0);
    EXPECT_EQ(space_->getTargetTolerance(), reach);
    EXPECT_EQ(space_->targetsAt(target + 0.5 * reach * Eigen::Vector3d::UnitX()), 1u);
    EXPECT_EQ(space_->targetsAt(target + 2.0 * reach * Eigen::Vector3d::UnitX()), 0u);
    space_->setTargets({target}, 1e-3);
    EXPECT_EQ(space_->getTargetTolerance(), 1e-3);
    EXPECT_EQ(space_->targetsAt(target + 5e-4 * Eigen::Vector3d::UnitY()), 1u);

    // Along a real arc: the state interpolation ends at, 1e-12 off the arc's computed end, has
    // the target reached.
    TipFrame moved({0, 0, 0}, {0, 0, 1}, {1, 0, 0});
    moved.spin(0.3);
    moved.insert(1.2, 1.5);
    space_->setTargets({moved.position() + Eigen::Vector3d::Constant(1e-12)}, 0.0);
    ob::ScopedState<> a(space_), b(space_), end(space_);
    NeedleStateSpace::setTipFrame(a.get(), TipFrame({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));
    NeedleStateSpace::setReached(a.get(), 0);
    NeedleStateSpace::setTipFrame(b.get(), moved);
    ASSERT_TRUE(space_->reaches(a.get(), b.get()));
    space_->interpolate(a.get(), b.get(), 1.0, end.get());
    EXPECT_EQ(NeedleStateSpace::getReached(end.get()), 1u);
}

TEST_P(NeedleSpaceTest, DegenerateHeadingsGiveFiniteConnections)
{
    ob::ScopedState<> a(space_), b(space_);
    const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(),
                                               Eigen::Vector3d::UnitY(),  -Eigen::Vector3d::UnitY(),
                                               Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
    for (const Eigen::Vector3d &heading : axes)
        for (const Eigen::Vector3d &toward : axes)
        {
            NeedleStateSpace::setTipFrame(a.get(),
                                          TipFrame(Eigen::Vector3d::Zero(), heading, heading.unitOrthogonal()));
            NeedleStateSpace::setTipFrame(b.get(), TipFrame(0.8 * toward, toward, toward.unitOrthogonal()));
            const double d = space_->distance(a.get(), b.get());
            EXPECT_TRUE(std::isfinite(d)) << heading.transpose() << " -> " << toward.transpose();
            space_->interpolate(a.get(), b.get(), 0.5, b.get());
            EXPECT_TRUE(NeedleStateSpace::getTipFrame(b.get()).position().allFinite());
        }
}

TEST(NeedleStateSpace, RejectsABadRadius)
{
    EXPECT_THROW(NeedleStateSpace(0.0), ompl::Exception);
    EXPECT_THROW(NeedleStateSpace(-1.0), ompl::Exception);
    EXPECT_THROW(NeedleStateSpace(std::nan("")), ompl::Exception);
    NeedleStateSpace space(2.0);
    EXPECT_TRUE(space.params().setParam("radius", "3.5"));
    EXPECT_EQ(space.getRadius(), 3.5);
    // Through setParam a bad radius is refused as OMPL expects: false, and the radius stays.
    for (const char *bad : {"-1", "0", "-0", "1e-320"})
    {
        EXPECT_FALSE(space.params().setParam("radius", bad)) << bad;
        EXPECT_EQ(space.getRadius(), 3.5) << bad;
    }
}

INSTANTIATE_TEST_SUITE_P(FixedAndDutyCycled, NeedleSpaceTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool> &info) {
                             return info.param ? "DutyCycled" : "FixedRadius";
                         });
