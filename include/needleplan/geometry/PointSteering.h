#ifndef NEEDLEPLAN_GEOMETRY_POINT_STEERING_H
#define NEEDLEPLAN_GEOMETRY_POINT_STEERING_H

#include "needleplan/geometry/TipFrame.h"

#include <Eigen/Core>

namespace needleplan
{
    /** \brief A connection from a tip pose towards a point: one spin, then one arc.

        The spin puts the point in the plane of the tip's heading and bevel, on the bevel's side;
        the arc then runs in that plane. When the point is reached, miss is 0 (up to round-off);
        otherwise the arc ends at the point of the circle closest to it. */
    struct PointSteering
    {
        /** \brief Spin applied first, in (-pi, pi] (right-hand rule about the heading). */
        double spin{0.0};
        /** \brief Curvature 1/r of the arc, in [0, 1/R] (0: straight, duty-cycled only). */
        double curvature{0.0};
        /** \brief Arc length (>= 0). */
        double length{0.0};
        /** \brief Distance from the arc's end to the point (0 when the point is reached). */
        double miss{0.0};

        /** \brief True if the arc ends within \e tolerance of the point. */
        bool reaches(double tolerance) const
        {
            return miss <= tolerance;
        }
        /** \brief The tip after the spin and the fraction \e fraction in [0, 1] of the arc; at 0
            it is \e from itself (the spin is applied for any fraction above 0). */
        TipFrame frameAt(const TipFrame &from, double fraction) const;
    };

    /** \brief The connection from \e from towards \e point for a needle of radius \e radius.

        With a fixed radius (the paper's needle) the arc has radius R: the point is reached only
        if it lies on one of the circles of radius R tangent to the heading (a horn torus). With
        duty-cycled spinning any radius r >= R is available, so every point in front of the tip
        (forward angle of at most pi) outside that torus is reached exactly, straight ahead
        included; for other points the connection falls back to the radius-R arc. */
    PointSteering steerTowards(const TipFrame &from, const Eigen::Vector3d &point, double radius, bool dutyCycled);
}  // namespace needleplan

#endif
