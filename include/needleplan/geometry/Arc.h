#ifndef NEEDLEPLAN_GEOMETRY_ARC_H
#define NEEDLEPLAN_GEOMETRY_ARC_H

#include <Eigen/Core>
#include <Eigen/Geometry>  // normal() uses cross()
#include <utility>

namespace needleplan
{
    class TipFrame;

    /** \brief A circular arc in 3-D: Q(s) = C + R (e1 cos s + e2 sin s), s in [0, angle].

        (e1, e2) is an orthonormal pair: e1 points from the centre to the arc's start and e2 is
        the heading there. The arc runs in the direction of increasing s, so its heading is
        t(s) = -e1 sin s + e2 cos s and the bevel (towards the centre) is -(e1 cos s + e2 sin s). */
    struct Arc
    {
        /** \brief Centre of the circle. */
        Eigen::Vector3d center{Eigen::Vector3d::Zero()};
        /** \brief Unit vector from the centre to the arc's start. */
        Eigen::Vector3d e1{Eigen::Vector3d::UnitX()};
        /** \brief Unit heading at the arc's start, orthogonal to e1. */
        Eigen::Vector3d e2{Eigen::Vector3d::UnitY()};
        /** \brief Radius of curvature (> 0). */
        double radius{1.0};
        /** \brief Forward angle swept, in [0, 2 pi). */
        double angle{0.0};

        /** \brief The arc that a tip in \e frame cuts when inserted by \e angle radians. */
        static Arc fromTip(const TipFrame &frame, double radius, double angle);

        /** \brief Arc length R * angle. */
        double length() const
        {
            return radius * angle;
        }
        /** \brief Unit normal of the arc's plane, e1 x e2. */
        Eigen::Vector3d normal() const
        {
            return e1.cross(e2);
        }
        /** \brief Point at parameter s. */
        Eigen::Vector3d pointAt(double s) const;
        /** \brief Unit heading at parameter s. */
        Eigen::Vector3d headingAt(double s) const;
        /** \brief Unit bevel direction (towards the centre) at parameter s. */
        Eigen::Vector3d bevelAt(double s) const;
        /** \brief The tip frame at parameter s. */
        TipFrame frameAt(double s) const;
        /** \brief Start point (s = 0). */
        Eigen::Vector3d start() const
        {
            return center + radius * e1;
        }
        /** \brief End point (s = angle). */
        Eigen::Vector3d end() const
        {
            return pointAt(angle);
        }
        /** \brief Exact minimum and maximum of direction . Q(s) over the arc (closed form). */
        std::pair<double, double> rangeAlong(const Eigen::Vector3d &direction) const;
        /** \brief Exact Euclidean distance from \e p to the arc (closed form). */
        double distanceTo(const Eigen::Vector3d &p) const;
        /** \brief Least distance from \e p to the arc's tangent lines (the line of the heading
            through each of its points), in closed form. */
        double tangentLineDistance(const Eigen::Vector3d &p) const;
    };
}  // namespace needleplan

#endif
