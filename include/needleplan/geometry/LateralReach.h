#ifndef NEEDLEPLAN_GEOMETRY_LATERAL_REACH_H
#define NEEDLEPLAN_GEOMETRY_LATERAL_REACH_H

#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/Shapes.h"

#include <Eigen/Core>

namespace needleplan
{
    /** \brief The least length of any path of curvature at most 1/R that ends at distance
        \e offset from the line of its initial heading (through its start).

        Along such a path the heading turns from the initial one by at most s / R after length
        s, so the speed away from the line is at most sin(min(s / R, pi / 2)). The offset after
        length L is therefore at most R (1 - cos(L / R)) up to L = pi R / 2 and R + (L - pi R / 2)
        beyond, and the least length is the inverse: 2 R asin(sqrt(offset / 2R)) up to offset R
        (the well-conditioned form of R acos(1 - offset / R)), then pi R / 2 + (offset - R). It
        holds for every needle path, any number of spins and straight pieces included, and is
        what the needle's curvature adds to the straight-line distance (docs/algorithms.md). */
    double leastLengthToOffset(double offset, double radius);

    /** \brief A lower bound on the length of any needle path (curvature at most 1/\e radius) that
        leaves a point of \e channel along the channel's heading there and reaches \e point: the
        distance to the channel, and leastLengthToOffset of the distance to its nearest tangent
        line, whichever is larger. */
    double leastPathLength(const Arc &channel, const Eigen::Vector3d &point, double radius);
    /** \brief The same from a point of a straight piece, leaving along it. */
    double leastPathLength(const Segment &channel, const Eigen::Vector3d &point, double radius);
}  // namespace needleplan

#endif
