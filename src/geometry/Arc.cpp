#include "needleplan/geometry/Arc.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/TipFrame.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace needleplan
{
    namespace
    {
        /** True if the circle parameter s lies in [0, angle], up to wrap-around. */
        bool withinArc(double s, double angle)
        {
            return wrapToTwoPi(s) <= angle;
        }
    }  // namespace

    Arc Arc::fromTip(const TipFrame &frame, double radius, double angle)
    {
        Arc arc;
        arc.radius = radius;
        arc.angle = angle;
        arc.center = frame.position() + radius * frame.bevel();
        arc.e1 = -frame.bevel();
        arc.e2 = frame.heading();
        return arc;
    }

    Eigen::Vector3d Arc::pointAt(double s) const
    {
        return center + radius * (e1 * std::cos(s) + e2 * std::sin(s));
    }

    Eigen::Vector3d Arc::headingAt(double s) const
    {
        return -e1 * std::sin(s) + e2 * std::cos(s);
    }

    Eigen::Vector3d Arc::bevelAt(double s) const
    {
        return -(e1 * std::cos(s) + e2 * std::sin(s));
    }

    TipFrame Arc::frameAt(double s) const
    {
        return TipFrame(pointAt(s), headingAt(s), bevelAt(s));
    }

    std::pair<double, double> Arc::rangeAlong(const Eigen::Vector3d &direction) const
    {
        // direction . Q(s) = c + p cos s + q sin s = c + amp cos(s - phase): a sinusoid whose
        // extremes over [0, angle] are at the ends or at the interior stationary points.
        const double c = direction.dot(center);
        const double p = radius * direction.dot(e1);
        const double q = radius * direction.dot(e2);
        const double amp = std::hypot(p, q);
        const double phase = std::atan2(q, p);
        const double atStart = c + p;
        const double atEnd = c + p * std::cos(angle) + q * std::sin(angle);
        double lo = std::min(atStart, atEnd);
        double hi = std::max(atStart, atEnd);
        if (withinArc(phase, angle))
            hi = c + amp;
        if (withinArc(phase + kPi, angle))
            lo = c - amp;
        return {lo, hi};
    }

    double Arc::distanceTo(const Eigen::Vector3d &p) const
    {
        // Squared distance to Q(s) is |p - C|^2 + R^2 - 2 R rho cos(s - psi): smallest at s = psi
        // on the circle, otherwise at the nearer end of the arc.
        const Eigen::Vector3d rel = p - center;
        const double x = rel.dot(e1);
        const double y = rel.dot(e2);
        const double psi = std::atan2(y, x);
        if (withinArc(psi, angle))
        {
            const double rho = std::hypot(x, y);
            const double z = rel.dot(normal());
            return std::hypot(rho - radius, z);
        }
        return std::min((p - start()).norm(), (p - end()).norm());
    }

    double Arc::tangentLineDistance(const Eigen::Vector3d &p) const
    {
        // The tangent line at s is Q(s) + t t(s); p's offset from it has the component
        // g(s) - R along the radius (g(s) = x cos s + y sin s = rho cos(s - psi)) and z along the
        // normal. g sweeps an interval over [0, angle]: the ends, and +-rho where s = psi or
        // psi + pi falls inside; the radial part is R's distance to that interval.
        const Eigen::Vector3d rel = p - center;
        const double x = rel.dot(e1);
        const double y = rel.dot(e2);
        const double z = rel.dot(normal());
        const double atEnd = x * std::cos(angle) + y * std::sin(angle);
        double lo = std::min(x, atEnd);
        double hi = std::max(x, atEnd);
        const double psi = std::atan2(y, x);
        const double rho = std::hypot(x, y);
        if (withinArc(psi, angle))
            hi = rho;
        if (withinArc(psi + kPi, angle))
            lo = -rho;
        const double radial = radius > hi ? radius - hi : (radius < lo ? lo - radius : 0.0);
        return std::hypot(radial, z);
    }
}  // namespace needleplan
