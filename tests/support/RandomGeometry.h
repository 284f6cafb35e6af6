// Seeded random arcs and points for the geometry batteries.
#ifndef NEEDLEPLAN_TESTS_RANDOM_GEOMETRY_H
#define NEEDLEPLAN_TESTS_RANDOM_GEOMETRY_H

#include "needleplan/geometry/Arc.h"

#include <Eigen/Geometry>
#include <random>

namespace testing_support
{
    class RandomGeometry
    {
    public:
        explicit RandomGeometry(unsigned seed) : engine_(seed)
        {
        }

        double uniform(double lo, double hi)
        {
            return std::uniform_real_distribution<double>(lo, hi)(engine_);
        }

        Eigen::Vector3d point(double half)
        {
            return {uniform(-half, half), uniform(-half, half), uniform(-half, half)};
        }

        Eigen::Vector3d unit()
        {
            Eigen::Vector3d v;
            do
                v = point(1.0);
            while (v.norm() < 0.1 || v.norm() > 1.0);
            return v.normalized();
        }

        /** An arc with a random frame, radius in [0.5, 3] and angle in (0, maxAngle). */
        needleplan::Arc arc(double maxAngle)
        {
            needleplan::Arc a;
            a.radius = uniform(0.5, 3.0);
            a.center = point(2.0);
            a.e1 = unit();
            a.e2 = a.e1.cross(unit()).normalized();
            a.angle = uniform(1e-3, maxAngle);
            return a;
        }

    private:
        std::mt19937_64 engine_;
    };
}  // namespace testing_support

#endif
