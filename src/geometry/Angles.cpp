#include "needleplan/geometry/Angles.h"

#include <Eigen/Geometry>
#include <cmath>

namespace needleplan
{
    double wrapToTwoPi(double a)
    {
        // fmod is exact and returns a itself when |a| < 2 pi: skip it there (the same double;
        // the turning points' closed form wraps millions of angles already in range).
        if (std::abs(a) < 2.0 * kPi)
        {
            if (!(a < 0.0))
                return a;
            const double shifted = a + 2.0 * kPi;
            return shifted >= 2.0 * kPi ? 0.0 : shifted;
        }
        double w = std::fmod(a, 2.0 * kPi);
        if (w < 0.0)
            w += 2.0 * kPi;
        return w >= 2.0 * kPi ? 0.0 : w;
    }

    double wrapToPi(double a)
    {
        double w = wrapToTwoPi(a);
        return w > kPi ? w - 2.0 * kPi : w;
    }

    double signedAngle(const Eigen::Vector3d &from, const Eigen::Vector3d &to, const Eigen::Vector3d &axis)
    {
        const double angle = std::atan2(from.cross(to).dot(axis), from.dot(to));
        return angle <= -kPi ? kPi : angle;  // atan2 may return -pi; the range is (-pi, pi]
    }
}  // namespace needleplan
