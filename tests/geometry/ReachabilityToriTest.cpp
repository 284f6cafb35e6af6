#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/ReachabilityTori.h"
#include "needleplan/geometry/TurningPoint.h"
#include "support/RandomGeometry.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace needleplan;
using testing_support::RandomGeometry;

TEST(ReachabilityTori, TorusFunctionSignsMatchThePaper)
{
    const Eigen::Vector3d centre(1, 2, 3), axis = Eigen::Vector3d(0, 0, 1);
    EXPECT_LT(torusFunction(centre + Eigen::Vector3d(2, 0, 0), centre, axis, 2.0, 0.5), 0.0);  // on the core circle
    EXPECT_NEAR(torusFunction(centre + Eigen::Vector3d(2.5, 0, 0), centre, axis, 2.0, 0.5), 0.0, 1e-14);
    EXPECT_GT(torusFunction(centre, centre, axis, 2.0, 0.5), 0.0);  // the hole of a ring torus
    // Axes with n_y = 0 or n_x = -n_z, where the paper's basis (16) breaks, work the same.
    const Eigen::Vector3d tilted = Eigen::Vector3d(1, 0, -1).normalized();
    EXPECT_TRUE(std::isfinite(torusFunction(Eigen::Vector3d(0.3, 0.1, 0.2), centre, tilted, 1.5, 3.0)));
}

TEST(ReachabilityTori, NeverRejectsATargetThatHasATurningPoint)
{
    RandomGeometry random(30);
    int rejected = 0, reachable = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const Arc arc = random.arc(kPi);
        const Eigen::Vector3d target = arc.center + random.point(3.5 * arc.radius);
        bool hasTurningPoint = false;
        for (const TurningPoint &tp : findTurningPoints(arc, target))
            hasTurningPoint = hasTurningPoint || (tp.next.angle > 0.0 && tp.next.angle < kPi);
        const bool admitted = mayReach(arc, target);
        if (hasTurningPoint)
        {
            ++reachable;
            EXPECT_TRUE(admitted) << "case " << i;
        }
        rejected += !admitted;
    }
    EXPECT_GT(reachable, 1000);
    EXPECT_GT(rejected, 1000);  // the filter does reject something
}

TEST(ReachabilityTori, AdmitsTargetsOnTheArcsOwnCircle)
{
    // A target on the arc's own circle, ahead of the arc, is reached by continuing along the
    // circle (spin 0): the degenerate case where the spindle test is an equality, |T - C|^2 - 3R^2
    // = -2R^2 = -2 R rho, decided within round-off. It must be admitted, and so must the points
    // within round-off of the circle.
    RandomGeometry random(34);
    int reachable = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Arc arc = random.arc(kPi);
        const double r = arc.radius;
        const double at = arc.angle + random.uniform(0.01, kPi - arc.angle);
        const double scale = 1.0 + random.uniform(-1e-14, 1e-14);
        const Eigen::Vector3d target = arc.center + scale * r * (std::cos(at) * arc.e1 + std::sin(at) * arc.e2);
        bool hasTurningPoint = false;
        for (const TurningPoint &tp : findTurningPoints(arc, target))
            hasTurningPoint = hasTurningPoint || (tp.next.angle > 0.0 && tp.next.angle < kPi);
        reachable += hasTurningPoint ? 1 : 0;
        EXPECT_TRUE(mayReach(arc, target)) << "case " << i << ", " << (hasTurningPoint ? "" : "no ") << "turning point";
    }
    EXPECT_GT(reachable, 1000) << reachable;
}
