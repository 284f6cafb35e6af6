#include "needleplan/search/AnalyticArcValidator.h"

#include "needleplan/Limits.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace needleplan
{
    AnalyticArcValidator::AnalyticArcValidator(double skinZ, std::optional<AlignedBox> tissue,
                                               std::vector<Sphere> spheres, double radius)
      : skinZ_(skinZ), tissue_(std::move(tissue)), spheres_(std::move(spheres)),
        tolerance_(limit::kBoundaryTolerance * radius)
    {
    }

    bool AnalyticArcValidator::isArcValid(const Arc &arc) const
    {
        // Every arc starts on the skin or on an earlier arc, so the z extent is the tightest test.
        const auto z = arc.rangeAlong(Eigen::Vector3d::UnitZ());
        if (z.first < skinZ_ - tolerance_)
            return false;
        if (tissue_)
        {
            if (z.first < tissue_->min.z() - tolerance_ || z.second > tissue_->max.z() + tolerance_)
                return false;
            for (int axis = 0; axis < 2; ++axis)
            {
                const auto range = arc.rangeAlong(Eigen::Vector3d::Unit(axis));
                if (range.first < tissue_->min[axis] - tolerance_ || range.second > tissue_->max[axis] + tolerance_)
                    return false;
            }
        }
        return std::none_of(spheres_.begin(), spheres_.end(),
                            [&](const Sphere &s) { return arc.distanceTo(s.center) <= s.radius; });
    }

    bool AnalyticArcValidator::isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        if (std::min(a.z(), b.z()) < skinZ_ - tolerance_)
            return false;
        if (tissue_ && !(tissue_->contains(a, tolerance_) && tissue_->contains(b, tolerance_)))
            return false;  // the box is convex: the ends decide
        const Eigen::Vector3d ab = b - a;
        const double len2 = ab.squaredNorm();
        return std::none_of(spheres_.begin(), spheres_.end(),
                            [&](const Sphere &s) {
                                const double t =
                                    len2 > 0.0 ? std::clamp((s.center - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
                                return (a + t * ab - s.center).norm() <= s.radius;
                            });
    }
}  // namespace needleplan
