// Seeded random needle paths of curvature at most 1/R, by the tests' own kinematics, for the
// batteries of the curvature-aware bounds (LateralReachTest, LengthBudgetTest).
#ifndef NEEDLEPLAN_TESTS_RANDOM_PATHS_H
#define NEEDLEPLAN_TESTS_RANDOM_PATHS_H

#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/TipFrame.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace testing_support
{
    inline Eigen::Vector3d randomUnit(std::mt19937_64 &rng)
    {
        std::normal_distribution<double> gauss;
        Eigen::Vector3d v(gauss(rng), gauss(rng), gauss(rng));
        return v.normalized();
    }

    /** A random arc of radius \e radius: a random tip frame, a random angle in (0, 2 pi). */
    inline needleplan::Arc randomArc(std::mt19937_64 &rng, double radius)
    {
        const double pi = std::acos(-1.0);
        std::uniform_real_distribution<double> angle(0.01, 2.0 * pi - 0.01);
        const Eigen::Vector3d heading = randomUnit(rng);
        const Eigen::Vector3d bevel = heading.cross(randomUnit(rng)).normalized();
        return needleplan::Arc::fromTip(needleplan::TipFrame(Eigen::Vector3d::Random(), heading, bevel), radius,
                                        angle(rng));
    }

    /** Every step of a random path of curvature at most 1/R from \e start along \e heading:
        \e pieces pieces, each after a spin to a random bending plane, of random curvature in
        [0, 1/R] (straight ones too) and up to \e maxSteps Euler steps of R/1000 of the test's
        own rotation of the heading; visit(position, length) after each step. */
    template <typename Visit>
    void walkRandomPath(std::mt19937_64 &rng, const Eigen::Vector3d &start, Eigen::Vector3d heading, double radius,
                        int pieces, double maxSteps, Visit visit)
    {
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        Eigen::Vector3d position = start;
        double length = 0.0;
        const double step = 1e-3 * radius;
        for (int piece = 0; piece < pieces; ++piece)
        {
            Eigen::Vector3d bend = heading.cross(randomUnit(rng)).normalized();
            const double curvature = unit(rng) < 0.2 ? 0.0 : (unit(rng) < 0.5 ? 1.0 : unit(rng)) / radius;
            const int steps = int(unit(rng) * maxSteps);
            for (int k = 0; k < steps; ++k)
            {
                const Eigen::AngleAxisd turn(curvature * step, heading.cross(bend).normalized());
                const Eigen::Vector3d next = (turn * heading).normalized();
                position += 0.5 * step * (heading + next);  // the chord of the step, shorter than it
                bend = (turn * bend).normalized();
                heading = next;
                length += step;
                visit(position, length);
            }
        }
    }
}  // namespace testing_support

#endif
