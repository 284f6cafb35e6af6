#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/TipFrame.h"
#include "ArcDistance.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <random>

using namespace needleplan;
using testing_support::RandomGeometry;

TEST(TipFrame, InsertFollowsTheArcAndRetractUndoesIt)
{
    RandomGeometry random(1);
    for (int i = 0; i < 200; ++i)
    {
        const Arc arc = random.arc(2.0 * kPi);
        TipFrame tip = arc.frameAt(0.0);
        tip.insert(arc.length(), arc.radius);
        EXPECT_LT((tip.position() - arc.end()).norm(), 1e-12 * arc.radius);
        EXPECT_LT((tip.heading() - arc.headingAt(arc.angle)).norm(), 1e-12);
        EXPECT_LT((tip.bevel() - arc.bevelAt(arc.angle)).norm(), 1e-12);
        tip.retract(arc.length(), arc.radius);
        EXPECT_LT((tip.position() - arc.start()).norm(), 1e-12 * arc.radius);
        EXPECT_LT((tip.heading() - arc.e2).norm(), 1e-12);
    }
}

TEST(TipFrame, SpinTurnsTheBevelByTheRightHandRule)
{
    TipFrame tip(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
    tip.spin(kPi / 2);  // about +z, x turns into y
    EXPECT_LT((tip.bevel() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
    EXPECT_EQ(tip.position(), Eigen::Vector3d::Zero());
    EXPECT_NEAR(signedAngle(Eigen::Vector3d::UnitX(), tip.bevel(), tip.heading()), kPi / 2, 1e-15);
    tip.spin(-kPi / 2);
    EXPECT_LT((tip.bevel() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
}

TEST(TipFrame, StaysOrthonormalOverManyMotions)
{
    RandomGeometry random(2);
    TipFrame tip(Eigen::Vector3d::Zero(), random.unit(), random.unit());
    for (int i = 0; i < 10000; ++i)
    {
        tip.insert(random.uniform(0.0, 2.0), 1.5);
        tip.spin(random.uniform(-kPi, kPi));
        tip.retract(random.uniform(0.0, 1.0), 1.5);
    }
    EXPECT_NEAR(tip.heading().norm(), 1.0, 1e-12);
    EXPECT_NEAR(tip.bevel().norm(), 1.0, 1e-12);
    EXPECT_NEAR(tip.heading().dot(tip.bevel()), 0.0, 1e-12);
}

TEST(Angles, SignedAngleCoversTheFullCircle)
{
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Vector3d from = axis.unitOrthogonal();
    for (double angle = -kPi + 1e-3; angle <= kPi; angle += 0.01)
    {
        const Eigen::Vector3d to = Eigen::AngleAxisd(angle, axis) * from;
        EXPECT_NEAR(signedAngle(from, to, axis), angle, 1e-12);
    }
    EXPECT_DOUBLE_EQ(signedAngle(from, -from, axis), kPi);  // the range is (-pi, pi]
    EXPECT_DOUBLE_EQ(wrapToPi(-kPi), kPi);
    EXPECT_DOUBLE_EQ(wrapToTwoPi(-1e-20), 0.0);  // never 2 pi itself
    EXPECT_DOUBLE_EQ(wrapToTwoPi(2.0 * kPi), 0.0);
}

TEST(Arc, RangeAlongAndDistanceAreExact)
{
    RandomGeometry random(3);
    for (int i = 0; i < 300; ++i)
    {
        const Arc arc = random.arc(2.0 * kPi);
        const Eigen::Vector3d direction = random.unit();
        const Eigen::Vector3d p = random.point(4.0);
        double lo = 1e300, hi = -1e300, nearest = 1e300;
        const int samples = 20000;
        for (int k = 0; k <= samples; ++k)
        {
            const Eigen::Vector3d q = arc.pointAt(arc.angle * k / samples);
            lo = std::min(lo, direction.dot(q));
            hi = std::max(hi, direction.dot(q));
            nearest = std::min(nearest, (q - p).norm());
        }
        const auto range = arc.rangeAlong(direction);
        const double slack = 1e-7 * arc.radius;  // sampling error, quadratic in the step
        EXPECT_LE(range.first, lo + 1e-12);
        EXPECT_GE(range.first, lo - slack);
        EXPECT_GE(range.second, hi - 1e-12);
        EXPECT_LE(range.second, hi + slack);
        EXPECT_LE(arc.distanceTo(p), nearest + 1e-12);
        EXPECT_GE(arc.distanceTo(p), nearest - slack);
    }
}

TEST(ArcDistance, GivesArcDistanceToBitForBitAlsoOnTheSectorsEdges)
{
    // The search's per-arc form of distanceTo (src/geometry/ArcDistance.h) decides most points
    // without atan2: it must give the very same double everywhere, and above all where a point's
    // direction lies on the arc's ends, at its centre, or half a turn away.
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double pi = std::acos(-1.0);
    std::size_t edges = 0;
    for (int trial = 0; trial < 2000; ++trial)
    {
        const Eigen::Vector3d heading = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        const Eigen::Vector3d bevel = heading.cross(Eigen::Vector3d(unit(rng), unit(rng), unit(rng))).normalized();
        const double angles[] = {0.0, 1e-12, 0.5, pi - 1e-15, pi, pi + 1e-12, 4.0, 2.0 * pi - 1e-9};
        const Arc arc = Arc::fromTip(TipFrame(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), heading, bevel),
                                     0.2 + 2.0 * (unit(rng) + 1.0), angles[trial % 8] + (trial % 16 < 8 ? 0.0 : 0.3));
        const detail::ArcDistance distance(arc);
        for (int k = 0; k < 20; ++k)
        {
            Eigen::Vector3d p = arc.center + 3.0 * arc.radius * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
            if (k < 8)
            {
                // Exactly along a direction of the sector's edges (0, the angle, and opposite).
                const double phi = k % 4 == 0 ? 0.0 : (k % 4 == 1 ? arc.angle : (k % 4 == 2 ? arc.angle + pi : pi));
                p = arc.center + (0.5 + k) * 0.3 * arc.radius * (arc.e1 * std::cos(phi) + arc.e2 * std::sin(phi)) +
                    unit(rng) * arc.normal();
                ++edges;
            }
            if (k == 8)
                p = arc.center;
            const double expected = arc.distanceTo(p);
            const double got = distance(p);
            ASSERT_EQ(std::memcmp(&expected, &got, sizeof got), 0)
                << trial << " " << k << ": " << expected << " " << got;
        }
    }
    EXPECT_GT(edges, 10000u);
}
