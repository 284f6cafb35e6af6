#include "ArcDistance.h"

#include "needleplan/geometry/Angles.h"

#include <algorithm>
#include <cmath>

namespace needleplan::detail
{
    namespace
    {
        /** How clearly, in sines of angles, a direction must lie inside or outside the arc's
            sector for the products to decide (round-off is about 1e-15). */
        constexpr double kSectorMargin = 1e-9;
    }  // namespace

    ArcDistance::ArcDistance(const Arc &arc)
      : arc_(&arc)
      , cosAngle_(std::cos(arc.angle))
      , sinAngle_(std::sin(arc.angle))
      , normal_(arc.normal())
      , start_(arc.start())
      // Arc::end(), the same expression from the same sine and cosine: the same point.
      , end_(arc.center + arc.radius * (arc.e1 * cosAngle_ + arc.e2 * sinAngle_))
    {
    }

    bool ArcDistance::withinArc(double x, double y) const
    {
        // phi = the direction's angle in [0, 2 pi); on the arc iff phi <= angle. With
        // sin(phi) ~ y and sin(phi - angle) ~ cos(angle) y - sin(angle) x (both times rho).
        const double margin = kSectorMargin * std::max(std::abs(x), std::abs(y));
        const double beyond = cosAngle_ * y - sinAngle_ * x;
        // Outside Arc's own range of angles, [0, 2 pi), only the exact test below decides.
        const bool inRange = arc_->angle >= 0.0 && arc_->angle < 2.0 * kPi;
        if (inRange && arc_->angle <= kPi)
        {
            if (y > margin && beyond < -margin)
                return true;
            if (y < -margin || beyond > margin)
                return false;
        }
        else if (inRange)
        {
            if (y < -margin && beyond > margin)
                return false;
            if (y > margin || beyond < -margin)
                return true;
        }
        return wrapToTwoPi(std::atan2(y, x)) <= arc_->angle;  // Arc::distanceTo's own test
    }

    double ArcDistance::operator()(const Eigen::Vector3d &p) const
    {
        // Arc::distanceTo, step for step.
        const Eigen::Vector3d rel = p - arc_->center;
        const double x = rel.dot(arc_->e1);
        const double y = rel.dot(arc_->e2);
        if (withinArc(x, y))
        {
            const double rho = std::hypot(x, y);
            const double z = rel.dot(normal_);
            return std::hypot(rho - arc_->radius, z);
        }
        return std::min((p - start_).norm(), (p - end_).norm());
    }
}  // namespace needleplan::detail
