#include "needleplan/geometry/LengthBudget.h"

#include "needleplan/geometry/Angles.h"

#include <algorithm>
#include <cmath>

namespace needleplan
{
    namespace
    {
        /** Far above the round-off of the limits and of the squared distances they are compared
            with (about 1e-15 relative), so that no start within the budget is ruled out. */
        constexpr double kMargin = 1e-9;

        /** The largest distance from its initial heading line a path of length \e length that
            bends at most 1 / \e radius can end at: leastLengthToOffset() inverted. */
        double largestOffset(double length, double radius)
        {
            if (length <= 0.5 * kPi * radius)
            {
                const double half = std::sin(0.5 * length / radius);  // 1 - cos x = 2 sin^2(x / 2), no cancellation
                return 2.0 * radius * half * half;
            }
            return radius + (length - 0.5 * kPi * radius);
        }
    }  // namespace

    LengthBudget::LengthBudget(double length, double radius)
      : chord_(-1.0), offset_(-1.0), chordSquared_(-1.0), offsetSquared_(-1.0)
    {
        if (!(length >= 0.0))
            return;  // NaN or negative: no path at all, and -1 is below every distance
        chord_ = length * (1.0 + kMargin);
        offset_ = largestOffset(length, radius) * (1.0 + kMargin) + kMargin * length;
        chordSquared_ = chord_ * chord_;
        offsetSquared_ = offset_ * offset_;
    }

    bool LengthBudget::mayReachNear(const Eigen::Vector3d &start, const Eigen::Vector3d &heading,
                                    const Eigen::Vector3d &point, double tolerance, double headingTolerance) const
    {
        // |d'| <= |d| + tolerance, and |d' x h'| <= |d x h| + tolerance + |d| headingTolerance
        // (|d x (h' - h)| <= |d| |h' - h|, |(d' - d) x h'| <= |d' - d|).
        if (!(chord_ >= 0.0))
            return false;
        const Eigen::Vector3d d = point - start;
        const double distance = d.norm();
        const double slack = tolerance + distance * headingTolerance;
        return !(distance > chord_ + tolerance) && !(d.cross(heading).norm() > offset_ + slack);
    }

    bool LengthBudget::mayReachFrom(const Arc &channel, const Eigen::Vector3d &point) const
    {
        // In the channel's frame (x, y in its plane, z along its normal, rho = |(x, y)|): the
        // circle is hypot(rho - R, z) away, and every tangent line at least hypot(max(R - rho, 0), z)
        // (the radial part of the offset is R's distance to rho cos(s - psi), within [-rho, rho]).
        const Eigen::Vector3d rel = point - channel.center;
        const double x = rel.dot(channel.e1);
        const double y = rel.dot(channel.e2);
        const double z = rel.dot(channel.normal());
        const double rho = std::sqrt(x * x + y * y);
        const double inside = std::max(channel.radius - rho, 0.0);
        return !((rho - channel.radius) * (rho - channel.radius) + z * z > chordSquared_) &&
               !(inside * inside + z * z > offsetSquared_);
    }
}  // namespace needleplan
