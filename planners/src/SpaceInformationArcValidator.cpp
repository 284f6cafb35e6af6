#include "needleplan/planners/SpaceInformationArcValidator.h"

#include "needleplan/statespaces/NeedleStateSpace.h"
#include "needleplan/statespaces/ArcMotionValidator.h"

#include <ompl/base/ScopedState.h>
#include <ompl/util/Exception.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace needleplan
{
    namespace ob = ompl::base;

    namespace
    {
        const NeedleStateSpace &needleSpace(const ob::SpaceInformationPtr &si)
        {
            const auto *space = dynamic_cast<const NeedleStateSpace *>(si->getStateSpace().get());
            if (space == nullptr)
                throw ompl::Exception("SpaceInformationArcValidator: the state space must be a NeedleStateSpace");
            return *space;
        }

        /** The position bounds of the space: the tissue the path must stay in. */
        AlignedBox tissueOf(const NeedleStateSpace &space)
        {
            const ob::RealVectorBounds &bounds = space.getBounds();
            AlignedBox box;
            box.min = Eigen::Vector3d(bounds.low[0], bounds.low[1], bounds.low[2]);
            box.max = Eigen::Vector3d(bounds.high[0], bounds.high[1], bounds.high[2]);
            return box;
        }

        /** Samples so that no two consecutive ones are farther apart than \e spacing, ends included. */
        unsigned sampleIntervals(double length, double spacing)
        {
            return unsigned(std::max(1.0, std::ceil(length / spacing)));
        }
    }  // namespace

    SpaceInformationArcValidator::SpaceInformationArcValidator(ob::SpaceInformationPtr si, double skinZ)
      : si_(std::move(si))
      , exact_(skinZ, tissueOf(needleSpace(si_)), {}, needleSpace(si_).getRadius())
      , spacing_(si_->getStateSpace()->getLongestValidSegmentLength())
    {
        if (const auto *motion = dynamic_cast<const ArcMotionValidator *>(si_->getMotionValidator().get()))
            arcs_ = motion->getArcValidator();
        if (!(spacing_ > 0.0))
            throw ompl::Exception("SpaceInformationArcValidator: the SpaceInformation must be set up");
    }

    bool SpaceInformationArcValidator::isArcValid(const Arc &arc) const
    {
        if (!exact_.isArcValid(arc))
            return false;
        if (arcs_)
            return arcs_->isArcValid(arc);
        ob::ScopedState<> state(si_);
        const unsigned intervals = sampleIntervals(arc.length(), spacing_);
        for (unsigned i = 0; i <= intervals; ++i)
        {
            NeedleStateSpace::setTipFrame(state.get(), arc.frameAt(arc.angle * double(i) / double(intervals)));
            if (!si_->isValid(state.get()))
                return false;
        }
        return true;
    }

    bool SpaceInformationArcValidator::isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const
    {
        if (!exact_.isSegmentValid(a, b))
            return false;
        if (arcs_)
            return arcs_->isSegmentValid(a, b);
        const Eigen::Vector3d heading = a == b ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d((b - a).normalized());
        ob::ScopedState<> state(si_);
        const unsigned intervals = sampleIntervals((b - a).norm(), spacing_);
        for (unsigned i = 0; i <= intervals; ++i)
        {
            const double f = double(i) / double(intervals);
            NeedleStateSpace::setTipFrame(state.get(),
                                          TipFrame((1.0 - f) * a + f * b, heading, heading.unitOrthogonal()));
            if (!si_->isValid(state.get()))
                return false;
        }
        return true;
    }
}  // namespace needleplan
