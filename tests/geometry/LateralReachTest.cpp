// The curvature-aware lower bounds (geometry/LateralReach.h, Arc::tangentLineDistance): the offset
// bound against random paths of curvature <= 1/R (the test's own kinematics: arcs of radius >= R
// joined by spins, straight pieces), tight on the extremal path; the tangent-line distance against
// a dense scan; and leastPathLength below every CS path and every turning-point arc from the channel.
#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/LateralReach.h"
#include "needleplan/geometry/TipFrame.h"
#include "needleplan/geometry/TurningPoint.h"
#include "support/RandomPaths.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

using namespace needleplan;
using testing_support::randomArc;

namespace
{
    const double kPiT = std::acos(-1.0);

    /** The offset from the start's heading line and the length, at every step of a random path
        of curvature at most 1/R from the origin along z. */
    template <typename Visit>
    void walkRandomPath(std::mt19937_64 &rng, double radius, Visit visit)
    {
        const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
        testing_support::walkRandomPath(rng, Eigen::Vector3d::Zero(), axis, radius, 6, 1500.0,
                                        [&](const Eigen::Vector3d &d, double length) {
                                            visit((d - d.dot(axis) * axis).norm(), length);
                                        });
    }
}  // namespace

TEST(LateralReach, TheOffsetBoundIsTheArcInverseAndJoinsItsStraightPart)
{
    const double radius = 1.5;
    EXPECT_EQ(leastLengthToOffset(0.0, radius), 0.0);
    EXPECT_EQ(leastLengthToOffset(-1.0, radius), 0.0);
    for (double r : {1e-12, 1e-6, 0.01, 0.3, 1.0, 1.5})
        EXPECT_NEAR(leastLengthToOffset(r, radius), radius * std::acos(1.0 - r / radius), 1e-7 * radius) << r;
    EXPECT_NEAR(leastLengthToOffset(radius, radius), 0.5 * kPiT * radius, 1e-14);
    EXPECT_NEAR(leastLengthToOffset(2.0 * radius, radius), 0.5 * kPiT * radius + radius, 1e-14);
    double previous = 0.0;
    for (double r = 1e-4; r < 4.0 * radius; r += 1e-3)
    {
        const double length = leastLengthToOffset(r, radius);
        EXPECT_GE(length, r);  // never below the offset itself
        EXPECT_GT(length, previous);
        previous = length;
    }
}

TEST(LateralReach, NoPathOfBoundedCurvatureLeavesItsHeadingLineFaster)
{
    std::mt19937_64 rng(20261216);
    const double radius = 0.8;
    for (int path = 0; path < 60; ++path)
        walkRandomPath(rng, radius, [&](double offset, double length) {
            ASSERT_LE(leastLengthToOffset(offset, radius), length * (1.0 + 1e-9)) << path;
        });
}

TEST(LateralReach, TheQuarterTurnThenStraightMeetsTheBound)
{
    // The extremal path: the full curvature in one plane up to a quarter turn, then straight.
    const double radius = 2.0;
    for (double length : {0.01, 0.5, 1.0, 3.0, 0.5 * kPiT * radius, 4.0, 9.0})
    {
        const double angle = std::min(length / radius, 0.5 * kPiT);
        const double offset = radius * (1.0 - std::cos(angle)) + (length - angle * radius);
        EXPECT_NEAR(leastLengthToOffset(offset, radius), length, 1e-9 * length) << length;
    }
}

TEST(LateralReach, TangentLineDistanceIsTheLeastOverTheArcsTangents)
{
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 300; ++trial)
    {
        const Arc arc = randomArc(rng, 0.5 + trial % 5 * 0.4);
        const Eigen::Vector3d p = arc.center + 2.0 * arc.radius * Eigen::Vector3d::Random();
        double sampled = std::numeric_limits<double>::infinity();
        const int samples = 20000;
        for (int k = 0; k <= samples; ++k)
        {
            const double s = arc.angle * k / samples;
            const Eigen::Vector3d q = arc.pointAt(s);
            const Eigen::Vector3d t = arc.headingAt(s);
            const Eigen::Vector3d d = p - q;
            sampled = std::min(sampled, (d - d.dot(t) * t).norm());
        }
        const double closed = arc.tangentLineDistance(p);
        EXPECT_LE(closed, sampled + 1e-12) << trial;
        EXPECT_GE(closed, sampled - 1e-3 * arc.radius) << trial;
    }
}

TEST(LateralReach, SegmentLineDistanceAndAPointSegment)
{
    const Segment segment{{0.0, 0.0, 0.0}, {0.0, 0.0, 2.0}};
    EXPECT_NEAR(segment.lineDistanceTo({3.0, 4.0, 7.0}), 5.0, 1e-15);
    EXPECT_EQ(Segment({{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}}).lineDistanceTo({3.0, 4.0, 7.0}), 0.0);
}

TEST(LateralReach, LeastPathLengthIsBelowEveryInsertionFromTheChannel)
{
    std::mt19937_64 rng(11);
    std::size_t turningPoints = 0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const double radius = 1.5;
        const Arc channel = randomArc(rng, radius);
        const Eigen::Vector3d p = channel.center + 1.5 * radius * Eigen::Vector3d::Random();
        const double bound = leastPathLength(channel, p, radius);
        EXPECT_GE(bound, channel.distanceTo(p));
        for (int k = 0; k <= 400; ++k)
        {
            const double length = shortestCsLength(channel.frameAt(channel.angle * k / 400), p, radius);
            if (std::isfinite(length))
                ASSERT_GE(length, bound * (1.0 - 1e-12)) << trial << " " << k;
        }
        for (const TurningPoint &tp : findTurningPoints(channel, p))
        {
            ++turningPoints;
            EXPECT_GE(tp.next.length(), bound * (1.0 - 1e-12)) << trial;
        }
        // From a straight piece: the CS paths from its points.
        const Segment straight{channel.end(), channel.end() + 0.7 * channel.headingAt(channel.angle)};
        const double fromSegment = leastPathLength(straight, p, radius);
        for (int k = 0; k <= 100; ++k)
        {
            const Eigen::Vector3d q = straight.a + (straight.b - straight.a) * (k / 100.0);
            const TipFrame frame(q, channel.headingAt(channel.angle), channel.bevelAt(channel.angle));
            const double length = shortestCsLength(frame, p, radius);
            if (std::isfinite(length))
                ASSERT_GE(length, fromSegment * (1.0 - 1e-12)) << trial << " " << k;
        }
    }
    EXPECT_GT(turningPoints, 100u);  // the turning-point check was exercised
}
