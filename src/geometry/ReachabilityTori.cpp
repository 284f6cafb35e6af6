#include "needleplan/geometry/ReachabilityTori.h"

#include <Eigen/Geometry>
#include <cmath>

namespace needleplan
{
    double torusFunction(const Eigen::Vector3d &p, const Eigen::Vector3d &centre, const Eigen::Vector3d &axis,
                         double majorRadius, double minorRadius)
    {
        // Eq. (14) needs only the height along the axis and the distance from it, which are
        // frame-free: this avoids the paper's basis (16), degenerate when n_y = 0.
        const Eigen::Vector3d rel = p - centre;
        const double height = rel.dot(axis);
        const double radial = (rel - height * axis).norm();
        const double ring = majorRadius - radial;
        return ring * ring + height * height - minorRadius * minorRadius;
    }

    bool mayReach(const Arc &arc, const Eigen::Vector3d &target)
    {
        const double r = arc.radius;
        const double reach = 2.0 * r * (1.0 + 1e-12);  // every new arc stays within 2R of its start
        if (torusFunction(target, arc.center, arc.normal(), r, reach) > 0.0)
            return false;  // outside the spindle torus about the whole circle
        // Where the nearest circle point lies off the arc, the arc's nearest point is an end:
        // the ball of radius 2R there holds the paper's horn torus at that end.
        return arc.distanceTo(target) <= reach;
    }
}  // namespace needleplan
