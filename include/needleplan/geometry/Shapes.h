#ifndef NEEDLEPLAN_GEOMETRY_SHAPES_H
#define NEEDLEPLAN_GEOMETRY_SHAPES_H

#include <Eigen/Core>

#include <algorithm>

namespace needleplan
{
    /** \brief A solid ball. */
    struct Sphere
    {
        /** \brief Centre. */
        Eigen::Vector3d center{Eigen::Vector3d::Zero()};
        /** \brief Radius (> 0). */
        double radius{0.0};
    };

    /** \brief A solid axis-aligned box; its boundary belongs to it. */
    struct AlignedBox
    {
        /** \brief Lower corner. */
        Eigen::Vector3d min{Eigen::Vector3d::Zero()};
        /** \brief Upper corner (componentwise >= min). */
        Eigen::Vector3d max{Eigen::Vector3d::Zero()};

        /** \brief True if \e p is inside or on the box, up to \e tolerance. */
        bool contains(const Eigen::Vector3d &p, double tolerance = 0.0) const
        {
            return (p.array() >= min.array() - tolerance).all() && (p.array() <= max.array() + tolerance).all();
        }
    };

    /** \brief A straight segment from a to b (a straight piece of needle path). */
    struct Segment
    {
        /** \brief Start. */
        Eigen::Vector3d a{Eigen::Vector3d::Zero()};
        /** \brief End. */
        Eigen::Vector3d b{Eigen::Vector3d::Zero()};

        /** \brief Euclidean distance from \e p to the segment. */
        double distanceTo(const Eigen::Vector3d &p) const
        {
            const Eigen::Vector3d ab = b - a;
            const double squared = ab.squaredNorm();
            const double t = squared > 0.0 ? std::clamp((p - a).dot(ab) / squared, 0.0, 1.0) : 0.0;
            return (a + t * ab - p).norm();
        }
        /** \brief Distance from \e p to the segment's line; 0 if the segment is a point (it has
            no line, and 0 is below the distance to any line through it). */
        double lineDistanceTo(const Eigen::Vector3d &p) const
        {
            const Eigen::Vector3d ab = b - a;
            const double length = ab.norm();
            return length > 0.0 ? (p - a).cross(ab).norm() / length : 0.0;
        }
    };
}  // namespace needleplan

#endif
