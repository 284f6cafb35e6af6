#include "needleplan/planners/MultiTargetGoal.h"

#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/util/Exception.h>

#include <cmath>
#include <limits>

namespace needleplan
{
    MultiTargetGoal::MultiTargetGoal(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector3d> targets,
                                     double tolerance)
      : ompl::base::GoalSampleableRegion(si), targets_(std::move(targets)), sampler_(si->allocStateSampler())
    {
        if (targets_.empty())
            throw ompl::Exception("MultiTargetGoal: at least one target is needed");
        for (const Eigen::Vector3d &target : targets_)
            if (!target.allFinite())
                throw ompl::Exception("MultiTargetGoal: every target coordinate must be finite");
        if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
            throw ompl::Exception("MultiTargetGoal: the tolerance must be a finite number >= 0");
        setThreshold(tolerance);
    }

    std::size_t MultiTargetGoal::nearestTarget(const ompl::base::State *state) const
    {
        const auto *s = state->as<ompl::base::SE3StateSpace::StateType>();
        const Eigen::Vector3d tip(s->getX(), s->getY(), s->getZ());
        std::size_t nearest = 0;
        for (std::size_t i = 1; i < targets_.size(); ++i)
            if ((targets_[i] - tip).squaredNorm() < (targets_[nearest] - tip).squaredNorm())
                nearest = i;
        return nearest;
    }

    double MultiTargetGoal::distanceGoal(const ompl::base::State *state) const
    {
        const auto *s = state->as<ompl::base::SE3StateSpace::StateType>();
        return (targets_[nearestTarget(state)] - Eigen::Vector3d(s->getX(), s->getY(), s->getZ())).norm();
    }

    void MultiTargetGoal::sampleGoal(ompl::base::State *state) const
    {
        sampler_->sampleUniform(state);
        const Eigen::Vector3d &target = targets_[nextSample_++ % targets_.size()];
        state->as<ompl::base::SE3StateSpace::StateType>()->setXYZ(target.x(), target.y(), target.z());
    }

    unsigned int MultiTargetGoal::maxSampleCount() const
    {
        return std::numeric_limits<unsigned int>::max();
    }

    void MultiTargetGoal::print(std::ostream &out) const
    {
        out << "Multi-target goal, tolerance " << getThreshold() << ", targets:";
        for (const Eigen::Vector3d &t : targets_)
            out << " (" << t.x() << ", " << t.y() << ", " << t.z() << ")";
        out << std::endl;
    }
}  // namespace needleplan
