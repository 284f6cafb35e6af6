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
        // The spindle torus f = (R - rho)^2 + z^2 - (2R)^2 <= 0, i.e. |T - C|^2 - 3R^2 <= 2 R rho,
        // decided without a square root: this runs once per arc in the search's inner loop.
        const double r = arc.radius;
        const Eigen::Vector3d rel = target - arc.center;
        const double x = rel.dot(arc.e1), y = rel.dot(arc.e2);
        const double slack = 4.0 * (1e-12 * r) * r;  // admits round-off on the torus surface
        const double lhs = rel.squaredNorm() - 3.0 * r * r - slack;
        return lhs <= 0.0 || lhs * lhs <= 4.0 * r * r * (x * x + y * y);
    }
}  // namespace needleplan
