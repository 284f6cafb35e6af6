#ifndef NEEDLEPLAN_GEOMETRY_FIRST_ARC_FAMILY_H
#define NEEDLEPLAN_GEOMETRY_FIRST_ARC_FAMILY_H

#include "needleplan/geometry/Arc.h"
#include <Eigen/Core>

namespace needleplan
{
    /** \brief The one-parameter family of minor arcs of radius R from a port to a target.

        The centres lie on the circle of radius sqrt(R^2 - d^2/4) about the chord's midpoint, in
        the plane orthogonal to the chord (d = chord length, which must be in (0, 2R]). The
        rotation angle alpha turns the centre about the chord direction by the right-hand rule.
        At alpha = 0 the centre lies in the plane of the port, the target and a reference point,
        on the reference point's side of the chord; without a usable reference point (none, or
        one on the chord's line) it lies along Eigen's unitOrthogonal() of the chord direction.
        This is the convention of docs/format.md. */
    class FirstArcFamily
    {
    public:
        /** \brief The family from \e port to \e target, with no reference point. */
        FirstArcFamily(const Eigen::Vector3d &port, const Eigen::Vector3d &target, double radius);
        /** \brief The family from \e port to \e target, alpha = 0 towards \e reference. */
        FirstArcFamily(const Eigen::Vector3d &port, const Eigen::Vector3d &target, double radius,
                       const Eigen::Vector3d &reference);

        /** \brief True if an arc of this radius joins port and target (0 < d <= 2R). */
        bool exists() const
        {
            return exists_;
        }
        /** \brief The arc at rotation \e alpha (radians). Requires exists(). */
        Arc arcAt(double alpha) const;
        /** \brief arcAt(alpha) from std::cos(alpha) and std::sin(alpha), for callers that
            reuse them across families; the same arc, bit for bit. */
        Arc arcAt(double cosAlpha, double sinAlpha) const;
        /** \brief Forward angle of every arc of the family, 2 asin(d / 2R). */
        double arcAngle() const
        {
            return arcAngle_;
        }
        /** \brief Arc length of every arc of the family. */
        double arcLength() const
        {
            return radius_ * arcAngle_;
        }

    private:
        void build(const Eigen::Vector3d &port, const Eigen::Vector3d &target, const Eigen::Vector3d *reference);

        Eigen::Vector3d port_;
        Eigen::Vector3d midpoint_;
        Eigen::Vector3d chordDir_;  // u: unit chord direction
        Eigen::Vector3d refDir_;    // v: centre direction at alpha = 0
        Eigen::Vector3d sideDir_;   // u x v
        double radius_;
        double halfChord_{0.0};
        double centreOffset_{0.0};  // sqrt(R^2 - d^2/4)
        double arcAngle_{0.0};
        bool exists_{false};
    };
}  // namespace needleplan

#endif
