#include "needleplan/geometry/FirstArcFamily.h"

#include <Eigen/Geometry>
#include <cmath>

namespace needleplan
{
    FirstArcFamily::FirstArcFamily(const Eigen::Vector3d &port, const Eigen::Vector3d &target, double radius)
      : radius_(radius)
    {
        build(port, target, nullptr);
    }

    FirstArcFamily::FirstArcFamily(const Eigen::Vector3d &port, const Eigen::Vector3d &target, double radius,
                                   const Eigen::Vector3d &reference)
      : radius_(radius)
    {
        build(port, target, &reference);
    }

    void FirstArcFamily::build(const Eigen::Vector3d &port, const Eigen::Vector3d &target,
                               const Eigen::Vector3d *reference)
    {
        port_ = port;
        const Eigen::Vector3d chord = target - port;
        const double d = chord.norm();
        exists_ = d > 0.0 && d <= 2.0 * radius_;
        if (!exists_)
            return;
        chordDir_ = chord / d;
        midpoint_ = port + 0.5 * chord;
        halfChord_ = 0.5 * d;
        centreOffset_ = std::sqrt(std::max(0.0, radius_ * radius_ - halfChord_ * halfChord_));
        arcAngle_ = 2.0 * std::atan2(halfChord_, centreOffset_);

        refDir_ = chordDir_.unitOrthogonal();
        if (reference != nullptr)
        {
            const Eigen::Vector3d w = *reference - port;
            const Eigen::Vector3d across = w - w.dot(chordDir_) * chordDir_;
            // A reference on (or numerically on) the chord's line defines no plane.
            if (across.norm() > 1e-12 * std::max(w.norm(), radius_))
                refDir_ = across.normalized();
        }
        sideDir_ = chordDir_.cross(refDir_);
    }

    Arc FirstArcFamily::arcAt(double alpha) const
    {
        return arcAt(std::cos(alpha), std::sin(alpha));
    }

    Arc FirstArcFamily::arcAt(double cosAlpha, double sinAlpha) const
    {
        const Eigen::Vector3d r = refDir_ * cosAlpha + sideDir_ * sinAlpha;
        Arc arc;
        arc.radius = radius_;
        arc.angle = arcAngle_;
        arc.center = midpoint_ + centreOffset_ * r;
        // e1 = (P - C)/R and the heading e2 = (h u - (d/2) r)/R are orthonormal by construction:
        // no normalisation, no division by a coordinate.
        arc.e1 = (-halfChord_ * chordDir_ - centreOffset_ * r) / radius_;
        arc.e2 = (centreOffset_ * chordDir_ - halfChord_ * r) / radius_;
        return arc;
    }
}  // namespace needleplan
