#ifndef NEEDLEPLAN_GEOMETRY_TURNING_POINT_H
#define NEEDLEPLAN_GEOMETRY_TURNING_POINT_H

#include "needleplan/geometry/Arc.h"
#include <array>
#include <cstddef>

namespace needleplan
{
    /** \brief A point on an inserted arc from which one spin and one new arc reach a target. */
    struct TurningPoint
    {
        /** \brief Parameter s of the point on the source arc, in [0, source.angle]. */
        double s{0.0};
        /** \brief The new arc, from the turning point (with the source's heading there) to the target. */
        Arc next;
        /** \brief Signed spin about the heading, from the old bevel to the new one, in (-pi, pi]. */
        double spin{0.0};
        /** \brief |g(s)|: the distance by which the new arc misses the target (round-off only). */
        double residual{0.0};
    };

    /** \brief All turning points on an arc for one target (at most two). */
    struct TurningPoints
    {
        /** \brief Number of valid entries in points. */
        std::size_t count{0};
        /** \brief The turning points, in increasing s. */
        std::array<TurningPoint, 2> points;

        /** \brief Begin iterator over the valid entries. */
        const TurningPoint *begin() const
        {
            return points.data();
        }
        /** \brief End iterator over the valid entries. */
        const TurningPoint *end() const
        {
            return points.data() + count;
        }
    };

    /** \brief Every turning point on \e arc for \e target: every root s in [0, arc.angle] of
        g(s) = sqrt(a^2 + (R - b)^2) - R (see docs/geometry.md), whatever its forward angle.

        The root problem is one-dimensional and, squared, linear in cos(s - psi), so all roots
        come in closed form: there are at most two on a full circle and only the one with
        sin(s - psi) < 0 has a forward angle below pi. A target on the arc's own circle makes g
        vanish everywhere; then only the arc's end points are reported. */
    TurningPoints findTurningPoints(const Arc &arc, const Eigen::Vector3d &target);

    /** \brief The turning point at parameter \e s of \e arc for \e target, whether or not \e s is
        a root; residual tells how far the resulting arc misses. Returns false when the target
        lies on the heading line (no arc plane is defined). */
    bool turningPointAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurningPoint &out);

    /** \brief The spin at parameter \e s of \e arc that turns its bevel into the plane of
        \e next, a new arc leaving there: turningPointAt()'s TurningPoint::spin, the same double,
        for searches that need it only for the few turning points they keep. */
    double spinAt(const Arc &arc, double s, const Arc &next);

    /** \brief g(s) of the one-dimensional formulation: zero iff one spin and one arc of radius R
        from Q(s) reach the target. Exposed for tests and for independent root finders. */
    double turningFunction(const Arc &arc, double s, const Eigen::Vector3d &target);
}  // namespace needleplan

#endif
