#include "needleplan/validity/FclArcValidator.h"

#include "needleplan/geometry/Angles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        /** The largest chord angle whose sagitta R (1 - cos(angle / 2)) is at most \e sagitta. */
        double maxChordAngle(double radius, double sagitta)
        {
            return std::min(0.5 * kPi, 2.0 * std::acos(std::max(-1.0, 1.0 - sagitta / radius)));
        }

        AlignedBox arcBounds(const Arc &arc, double margin)
        {
            AlignedBox box;
            for (int axis = 0; axis < 3; ++axis)
            {
                const auto range = arc.rangeAlong(Eigen::Vector3d::Unit(axis));
                box.min[axis] = range.first - margin;
                box.max[axis] = range.second + margin;
            }
            return box;
        }
    }  // namespace

    FclArcValidator::FclArcValidator(std::shared_ptr<const ObstacleEnvironment> environment, double needleRadius,
                                     double tolerance)
      : environment_(std::move(environment)), needleRadius_(needleRadius), tolerance_(tolerance)
    {
        if (!environment_)
            throw std::invalid_argument("FclArcValidator: no environment");
        if (!(needleRadius >= 0.0) || !std::isfinite(needleRadius))
            throw std::invalid_argument("FclArcValidator: the needle radius must be a finite number >= 0");
        if (!(tolerance > 0.0) || !std::isfinite(tolerance))
            throw std::invalid_argument("FclArcValidator: the tolerance must be a finite number > 0");
    }

    unsigned FclArcValidator::capsuleCount(const Arc &arc) const
    {
        const double chord = maxChordAngle(arc.radius, 0.5 * tolerance_);
        return unsigned(std::max(1.0, std::ceil(arc.angle / chord)));
    }

    bool FclArcValidator::mayTouch(const Arc &arc) const
    {
        return environment_->mayTouch(arcBounds(arc, needleRadius_ + tolerance_));
    }

    unsigned FclArcValidator::firstCollision(const Arc &arc) const
    {
        const unsigned n = capsuleCount(arc);
        if (!mayTouch(arc))
            return n;
        const double step = arc.angle / double(n);
        const double inflated = needleRadius_ + arc.radius * (1.0 - std::cos(0.5 * step));
        Eigen::Vector3d from = arc.start();
        for (unsigned k = 0; k < n; ++k)
        {
            const Eigen::Vector3d to = k + 1 == n ? arc.end() : arc.pointAt(step * double(k + 1));
            if (environment_->collidesWithCapsule(from, to, inflated))
                return k;
            from = to;
        }
        // Touching no surface, the arc is wholly inside or wholly outside each mesh.
        return environment_->contains(arc.start()) ? 0 : n;
    }

    bool FclArcValidator::isArcValid(const Arc &arc) const
    {
        return firstCollision(arc) == capsuleCount(arc);
    }

    double FclArcValidator::validFraction(const Arc &arc) const
    {
        return double(firstCollision(arc)) / double(capsuleCount(arc));
    }

    bool FclArcValidator::isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        return !environment_->collidesWithCapsule(a, b, needleRadius_) && !environment_->contains(a);
    }

    double FclArcValidator::clearance(const Arc &arc) const
    {
        if (environment_->size() == 0)
            return std::numeric_limits<double>::infinity();
        const unsigned n = capsuleCount(arc);
        const double step = arc.angle / double(n);
        const double inflated = needleRadius_ + arc.radius * (1.0 - std::cos(0.5 * step));
        double least = std::numeric_limits<double>::infinity();
        for (unsigned k = 0; k < n; ++k)
            least = std::min(least, environment_->distanceToCapsule(arc.pointAt(step * double(k)),
                                                                    arc.pointAt(step * double(k + 1)), inflated));
        return least;
    }
}  // namespace needleplan
