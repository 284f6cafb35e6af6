#include "needleplan/validity/ArcMotionValidator.h"

#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Exception.h>

namespace needleplan
{
    ArcMotionValidator::ArcMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                           std::shared_ptr<const ArcValidator> arcs)
      : ompl::base::MotionValidator(si)
      , space_(dynamic_cast<const NeedleStateSpace *>(si->getStateSpace().get()))
      , arcs_(std::move(arcs))
    {
        if (space_ == nullptr)
            throw ompl::Exception("ArcMotionValidator: the state space must be a NeedleStateSpace");
        if (!arcs_)
            throw ompl::Exception("ArcMotionValidator: no arc validator");
    }

    bool ArcMotionValidator::prefixValid(const ompl::base::State *s1, const ompl::base::State *s2, double fraction) const
    {
        const PointSteering steering = space_->steer(s1, s2);
        TipFrame start = NeedleStateSpace::getTipFrame(s1);
        start.spin(steering.spin);
        const double length = fraction * steering.length;
        if (length <= 0.0)
            return true;
        if (steering.curvature <= 0.0)  // duty-cycled straight insertion
            return arcs_->isSegmentValid(start.position(), start.position() + length * start.heading());
        return arcs_->isArcValid(Arc::fromTip(start, 1.0 / steering.curvature, length * steering.curvature));
    }

    bool ArcMotionValidator::arrives(const ompl::base::State *s1, const ompl::base::State *s2) const
    {
        // The needle can be in s2 after the motion only if the arc ends at s2's position with
        // s2's heading; the bevel may differ, since a spin in place costs nothing.
        const TipFrame arrival = space_->steer(s1, s2).frameAt(NeedleStateSpace::getTipFrame(s1), 1.0);
        const TipFrame target = NeedleStateSpace::getTipFrame(s2);
        return (arrival.position() - target.position()).norm() <= space_->getReachTolerance() &&
               (arrival.heading() - target.heading()).norm() <= 1e-7;
    }

    bool ArcMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const
    {
        const bool ok = arrives(s1, s2) && si_->isValid(s2) && prefixValid(s1, s2, 1.0);
        ok ? ++valid_ : ++invalid_;
        return ok;
    }

    bool ArcMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                                         std::pair<ompl::base::State *, double> &lastValid) const
    {
        if (checkMotion(s1, s2))
            return true;
        double good = 0.0, bad = 1.0;
        while (bad - good > 1e-6)
        {
            const double mid = 0.5 * (good + bad);
            (prefixValid(s1, s2, mid) ? good : bad) = mid;
        }
        if (lastValid.first != nullptr)
            space_->interpolate(s1, s2, good, lastValid.first);
        lastValid.second = good;
        return false;
    }
}  // namespace needleplan
