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

    LengthBudget::LengthBudget(double length, double radius) : chordSquared_(-1.0), offsetSquared_(-1.0)
    {
        if (!(length >= 0.0))
            return;  // NaN or negative: no path at all, and -1 is below every squared distance
        const double chord = length * (1.0 + kMargin);
        const double offset = largestOffset(length, radius) * (1.0 + kMargin) + kMargin * length;
        chordSquared_ = chord * chord;
        offsetSquared_ = offset * offset;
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
