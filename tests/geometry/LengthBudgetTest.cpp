// LengthBudget (geometry/LengthBudget.h), the cut on the legs through waypoints: it never rules
// out a point that a path of curvature at most 1/R reaches within the budget (random paths of the
// test's own kinematics from a start, CS paths and turning-point arcs from a channel), it is
// tight on the extremal path (the full curvature, then straight), and it rules out real shares of
// points beyond the budget; a negative or NaN budget reaches nothing.
#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/LengthBudget.h"
#include "needleplan/geometry/TipFrame.h"
#include "needleplan/geometry/TurningPoint.h"
#include "support/RandomPaths.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

using namespace needleplan;
using testing_support::randomArc;
using testing_support::randomUnit;
using testing_support::walkRandomPath;

namespace
{
    const double kPiT = std::acos(-1.0);
}  // namespace

TEST(LengthBudget, NoPathOfBoundedCurvatureEndsWhereItRulesOut)
{
    std::mt19937_64 rng(20261224);
    const double radius = 1.5;
    int ruledOut = 0, points = 0;
    for (int path = 0; path < 60; ++path)
    {
        const Eigen::Vector3d start = Eigen::Vector3d::Random();
        const Eigen::Vector3d heading = randomUnit(rng);
        walkRandomPath(rng, start, heading, radius, 5, 1200.0, [&](const Eigen::Vector3d &position, double length) {
            ASSERT_TRUE(LengthBudget(length, radius).mayReach(start, heading, position)) << path << " " << length;
            ++points;
            ruledOut += !LengthBudget(0.7 * length, radius).mayReach(start, heading, position);
        });
    }
    EXPECT_GT(ruledOut, points / 4);  // the test can fail: a budget short of the path rules points out
}

TEST(LengthBudget, IsTightOnTheFullCurvatureThenStraight)
{
    // The path that leaves its heading line fastest: the full curvature up to a quarter turn,
    // then straight. Its end is reached with its own length, and with one part in a million
    // less the offset alone rules it out (the chord is shorter than the budget).
    const double radius = 2.0;
    const Eigen::Vector3d start(0.3, -0.2, 0.1), heading = Eigen::Vector3d::UnitZ(), bend = Eigen::Vector3d::UnitX();
    for (double length : {0.01, 0.5, 1.0, 3.0, 0.5 * kPiT * radius, 4.0, 9.0})
    {
        const double angle = std::min(length / radius, 0.5 * kPiT);
        const Eigen::Vector3d bent = heading * std::cos(angle) + bend * std::sin(angle);
        const Eigen::Vector3d end = start + radius * (std::sin(angle) * heading + (1.0 - std::cos(angle)) * bend) +
                                    (length - angle * radius) * bent;
        EXPECT_TRUE(LengthBudget(length, radius).mayReach(start, heading, end)) << length;
        EXPECT_FALSE(LengthBudget(length * (1.0 - 1e-6), radius).mayReach(start, heading, end)) << length;
        EXPECT_LT((end - start).norm(), length * (1.0 - 1e-6)) << length;
    }
}

TEST(LengthBudget, FromAChannelItRulesOutNoPointAnInsertionReaches)
{
    // Every insertion that leaves the channel along its heading: the turning-point arcs of the
    // closed form and the shortest CS path from points all along the channel.
    std::mt19937_64 rng(12);
    const double radius = 1.5;
    int checked = 0, turningPoints = 0, ruledOut = 0, trials = 0;
    for (int trial = 0; trial < 400; ++trial)
    {
        const Arc channel = randomArc(rng, radius);
        const Eigen::Vector3d p = channel.center + 1.5 * radius * Eigen::Vector3d::Random();
        double least = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 200; ++k)
        {
            const double length = shortestCsLength(channel.frameAt(channel.angle * k / 200), p, radius);
            if (!std::isfinite(length))
                continue;
            ++checked;
            least = std::min(least, length);
            ASSERT_TRUE(LengthBudget(length, radius).mayReachFrom(channel, p)) << trial << " " << k;
        }
        for (const TurningPoint &tp : findTurningPoints(channel, p))
        {
            ++turningPoints;
            least = std::min(least, tp.next.length());
            ASSERT_TRUE(LengthBudget(tp.next.length(), radius).mayReachFrom(channel, p)) << trial;
        }
        if (std::isfinite(least))
        {
            ++trials;
            ruledOut += !LengthBudget(0.25 * least, radius).mayReachFrom(channel, p);
        }
    }
    EXPECT_GT(checked, 10000);
    EXPECT_GT(turningPoints, 100);
    EXPECT_GT(ruledOut, trials / 4);
}

TEST(LengthBudget, ANegativeOrNaNBudgetReachesNothingAndZeroOnlyTheStart)
{
    const Eigen::Vector3d start(1.0, 2.0, 3.0), heading = Eigen::Vector3d::UnitY();
    const Arc channel = Arc::fromTip(TipFrame(start, heading, Eigen::Vector3d::UnitX()), 1.5, 1.0);
    for (double budget : {-1e-12, -1.0, std::numeric_limits<double>::quiet_NaN()})
    {
        EXPECT_FALSE(LengthBudget(budget, 1.5).mayReach(start, heading, start)) << budget;
        EXPECT_FALSE(LengthBudget(budget, 1.5).mayReachFrom(channel, start)) << budget;
    }
    EXPECT_TRUE(LengthBudget(0.0, 1.5).mayReach(start, heading, start));
    EXPECT_TRUE(LengthBudget(0.0, 1.5).mayReachFrom(channel, channel.pointAt(0.4)));
    EXPECT_FALSE(LengthBudget(0.0, 1.5).mayReach(start, heading, start + 1e-6 * heading));
    const double infinite = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(LengthBudget(infinite, 1.5).mayReach(start, heading, start + 1e6 * Eigen::Vector3d::UnitZ()));
}

TEST(LengthBudget, NearAStartItKeepsEveryStartWithinTheTolerance)
{
    // mayReachNear(start, heading, point, e, eh) must be true wherever mayReach is for a start
    // moved by up to e and a heading by up to eh: random points at the budget's very edge.
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double radius = 1.5;
    int kept = 0, tried = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const Eigen::Vector3d start = Eigen::Vector3d::Random();
        const Eigen::Vector3d heading = randomUnit(rng);
        const Eigen::Vector3d point = start + 3.0 * radius * unit(rng) * randomUnit(rng);
        const double tolerance = 1e-6 * radius;
        const Eigen::Vector3d movedStart = start + tolerance * unit(rng) * randomUnit(rng);
        const Eigen::Vector3d movedHeading = (heading + 1e-6 * unit(rng) * randomUnit(rng)).normalized();
        // The budget at which the moved start only just reaches the point.
        const Eigen::Vector3d d = point - movedStart;
        double lo = 0.0, hi = 10.0 * radius;
        for (int k = 0; k < 80; ++k)
        {
            const double mid = 0.5 * (lo + hi);
            (LengthBudget(mid, radius).mayReach(movedStart, movedHeading, point) ? hi : lo) = mid;
        }
        const LengthBudget budget(hi, radius);
        if (!budget.mayReach(movedStart, movedHeading, point))
            continue;
        ++tried;
        ASSERT_TRUE(budget.mayReachNear(start, heading, point, tolerance, 1e-6 * 1.0000001)) << i << " " << d.norm();
        kept += budget.mayReach(start, heading, point) ? 0 : 1;
    }
    EXPECT_GT(tried, 19000);
    EXPECT_GT(kept, 1000);  // where mayReach alone would have ruled the start out
}
