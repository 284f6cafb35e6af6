#include "needleplan/geometry/TipFrame.h"

#include <Eigen/Geometry>
#include <cmath>

namespace needleplan
{
    TipFrame::TipFrame(const Eigen::Vector3d &position, const Eigen::Vector3d &heading, const Eigen::Vector3d &bevel)
      : position_(position), heading_(heading), bevel_(bevel)
    {
        orthonormalize();
    }

    void TipFrame::orthonormalize()
    {
        // Gram-Schmidt: round-off in t . b would otherwise grow with every motion.
        heading_.normalize();
        bevel_ = (bevel_ - bevel_.dot(heading_) * heading_).normalized();
    }

    void TipFrame::insert(double length, double radius)
    {
        advance(length / radius, radius);
    }

    void TipFrame::retract(double length, double radius)
    {
        advance(-length / radius, radius);
    }

    void TipFrame::spin(double angle)
    {
        const Eigen::Vector3d side = heading_.cross(bevel_);
        bevel_ = bevel_ * std::cos(angle) + side * std::sin(angle);
        orthonormalize();
    }

    void TipFrame::advance(double angle, double radius)
    {
        // On the circle with centre C = p + R b: p(phi) = C - R b cos(phi) + R t sin(phi).
        const Eigen::Vector3d centre = position_ + radius * bevel_;
        const double c = std::cos(angle);
        const double s = std::sin(angle);
        const Eigen::Vector3d heading = heading_ * c + bevel_ * s;
        const Eigen::Vector3d bevel = bevel_ * c - heading_ * s;
        position_ = centre - radius * bevel;
        heading_ = heading;
        bevel_ = bevel;
        orthonormalize();
    }
}  // namespace needleplan
