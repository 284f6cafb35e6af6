#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

using namespace needleplan;
using testing_support::RandomGeometry;

namespace
{
    void expectJoins(const Arc &arc, const Eigen::Vector3d &port, const Eigen::Vector3d &target)
    {
        ASSERT_TRUE(arc.center.allFinite() && arc.e1.allFinite() && arc.e2.allFinite());
        EXPECT_NEAR(arc.e1.norm(), 1.0, 1e-14);
        EXPECT_NEAR(arc.e2.norm(), 1.0, 1e-14);
        EXPECT_NEAR(arc.e1.dot(arc.e2), 0.0, 1e-14);
        EXPECT_LT((arc.start() - port).norm(), 1e-13 * arc.radius);
        EXPECT_LT((arc.end() - target).norm(), 1e-13 * arc.radius);
    }
}  // namespace

TEST(FirstArcFamily, EveryRotationJoinsPortAndTargetByTheMinorArc)
{
    RandomGeometry random(10);
    for (int i = 0; i < 200; ++i)
    {
        const double radius = random.uniform(0.5, 3.0);
        const Eigen::Vector3d port = random.point(1.0);
        const Eigen::Vector3d target = port + random.unit() * random.uniform(1e-3, 2.0 * radius);
        const FirstArcFamily family(port, target, radius, random.point(2.0));
        ASSERT_TRUE(family.exists());
        const double d = (target - port).norm();
        EXPECT_NEAR(family.arcAngle(), 2.0 * std::asin(d / (2.0 * radius)), 1e-12);
        for (int k = 0; k < 16; ++k)
            expectJoins(family.arcAt(2.0 * kPi * k / 16), port, target);
    }
}

TEST(FirstArcFamily, ZeroRotationPutsTheCentreTowardsTheReference)
{
    const Eigen::Vector3d port(0.55, 0.45, 0.0), first(0.4, 0.3, 1.4), second(0.3, 0.65, 1.5);
    const FirstArcFamily family(port, first, 1.5, second);
    const Arc arc = family.arcAt(0.0);
    const Eigen::Vector3d planeNormal = (first - port).cross(second - port).normalized();
    EXPECT_NEAR((arc.center - port).dot(planeNormal), 0.0, 1e-14);
    const Eigen::Vector3d u = (first - port).normalized();
    const Eigen::Vector3d towardsSecond = (second - port) - (second - port).dot(u) * u;
    EXPECT_GT((arc.center - (port + first) / 2).dot(towardsSecond), 0.0);
    // Right-hand rule about the chord: a small positive rotation moves the centre along u x v.
    const Eigen::Vector3d v = towardsSecond.normalized();
    const Eigen::Vector3d moved = family.arcAt(1e-6).center - arc.center;
    EXPECT_GT(moved.dot(u.cross(v)), 0.0);
}

TEST(FirstArcFamily, ReferenceOnTheChordLineFallsBackToUnitOrthogonal)
{
    const Eigen::Vector3d port(0, 0, 0), target(0.2, 0.1, 1.0);
    const FirstArcFamily family(port, target, 1.5, 2.0 * target);
    const Eigen::Vector3d u = target.normalized();
    const Eigen::Vector3d offset = family.arcAt(0.0).center - target / 2;
    EXPECT_LT((offset.normalized() - u.unitOrthogonal()).norm(), 1e-12);
    const FirstArcFamily none(port, target, 1.5);
    EXPECT_LT((none.arcAt(0.0).center - family.arcAt(0.0).center).norm(), 1e-15);
}

TEST(FirstArcFamily, ExistsOnlyWithinTwoRadii)
{
    const Eigen::Vector3d port(0, 0, 0);
    EXPECT_FALSE(FirstArcFamily(port, Eigen::Vector3d(0, 0, 3.0 + 1e-9), 1.5).exists());
    EXPECT_FALSE(FirstArcFamily(port, port, 1.5).exists());
    const FirstArcFamily semicircle(port, Eigen::Vector3d(0, 0, 3.0), 1.5);
    ASSERT_TRUE(semicircle.exists());
    EXPECT_NEAR(semicircle.arcAngle(), kPi, 1e-15);
    expectJoins(semicircle.arcAt(0.3), port, Eigen::Vector3d(0, 0, 3.0));
}

// The paper's Eqs. (1)-(4) divide by n_y, by A_x + A_z and by n_x - n_z: arc planes with n_y = 0,
// n_x = n_z or n_x = -n_z give NaN there. Chords along these directions sweep all such planes.
TEST(FirstArcFamily, DegenerateOrientationsOfThePaperStayExact)
{
    const Eigen::Vector3d chords[] = {{0, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, 1}, {0, 1, 0},
                                      {1, 1, 1}, {1, 0, 0}, {1, -1, 1}, {0, 1, 1}};
    int planesWithZeroNy = 0, planesWithEqualXz = 0, planesWithOppositeXz = 0;
    for (const Eigen::Vector3d &chord : chords)
    {
        const Eigen::Vector3d port(0.1, 0.2, 0.0), target = port + 1.2 * chord.normalized();
        const FirstArcFamily family(port, target, 1.5);
        for (int k = 0; k < 360; ++k)
        {
            const Arc arc = family.arcAt(2.0 * kPi * k / 360);
            expectJoins(arc, port, target);
            const Eigen::Vector3d n = arc.normal();
            planesWithZeroNy += std::abs(n.y()) < 1e-12;
            planesWithEqualXz += std::abs(n.x() - n.z()) < 1e-12;
            planesWithOppositeXz += std::abs(n.x() + n.z()) < 1e-12;
        }
    }
    EXPECT_GT(planesWithZeroNy, 0);
    EXPECT_GT(planesWithEqualXz, 0);
    EXPECT_GT(planesWithOppositeXz, 0);
}
