#ifndef NEEDLEPLAN_GEOMETRY_ANGLES_H
#define NEEDLEPLAN_GEOMETRY_ANGLES_H

#include <Eigen/Core>

namespace needleplan
{
    /** \brief pi, as a double. */
    constexpr double kPi = 3.14159265358979323846;

    /** \brief The angle \e a mapped into [0, 2 pi). */
    double wrapToTwoPi(double a);

    /** \brief The angle \e a mapped into (-pi, pi]. */
    double wrapToPi(double a);

    /** \brief The signed angle, right-hand rule about the unit \e axis, that turns \e from into
        \e to; both are assumed orthogonal to \e axis. Result in (-pi, pi]. Uses atan2 of two
        projections, so it is exact in every orientation (no acos). */
    double signedAngle(const Eigen::Vector3d &from, const Eigen::Vector3d &to, const Eigen::Vector3d &axis);

    /** \brief The k-th of n rotation samples, 2 pi k / n. Computed as 2 pi (k / n): the quotient
        is correctly rounded, so k / n and (m k) / (m n) give the same double and a finer set of
        samples reproduces every coarser one bit for bit. */
    inline double rotationSample(unsigned k, unsigned n)
    {
        return 2.0 * kPi * (double(k) / double(n));
    }

    /** \brief Degrees from radians. */
    inline double toDegrees(double radians)
    {
        return radians * 180.0 / kPi;
    }
}  // namespace needleplan

#endif
