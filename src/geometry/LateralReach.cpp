#include "needleplan/geometry/LateralReach.h"

#include "needleplan/geometry/Angles.h"

#include <algorithm>
#include <cmath>

namespace needleplan
{
    double leastLengthToOffset(double offset, double radius)
    {
        const double r = std::max(offset, 0.0);
        if (r <= radius)
            return 2.0 * radius * std::asin(std::sqrt(0.5 * r / radius));
        return 0.5 * kPi * radius + (r - radius);
    }

    double leastPathLength(const Arc &channel, const Eigen::Vector3d &point, double radius)
    {
        return std::max(channel.distanceTo(point), leastLengthToOffset(channel.tangentLineDistance(point), radius));
    }

    double leastPathLength(const Segment &channel, const Eigen::Vector3d &point, double radius)
    {
        return std::max(channel.distanceTo(point), leastLengthToOffset(channel.lineDistanceTo(point), radius));
    }
}  // namespace needleplan
