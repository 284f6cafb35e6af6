#include "needleplan/planners/MultiTargetGoal.h"

#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <string>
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
        auto *space = dynamic_cast<NeedleStateSpace *>(si->getStateSpace().get());
        if (space == nullptr)
            throw ompl::Exception("MultiTargetGoal: the state space must be a NeedleStateSpace");
        if (targets_.size() > NeedleStateSpace::kMaxTargets)
            throw ompl::Exception("MultiTargetGoal: at most " + std::to_string(NeedleStateSpace::kMaxTargets) +
                                  " targets");
        space->setTargets(targets_, tolerance);
    }

    std::uint32_t MultiTargetGoal::spaceMask() const
    {
        // A state's mask counts the space's targets. Another goal made on the same space may
        // have set others: then this goal's are those of the space's at the same places, and a
        // target the space does not record is never reached.
        const std::vector<Eigen::Vector3d> &recorded = si_->getStateSpace()->as<NeedleStateSpace>()->getTargets();
        if (recorded == targets_)
            return si_->getStateSpace()->as<NeedleStateSpace>()->allTargets();
        std::uint32_t mask = 0;
        for (const Eigen::Vector3d &target : targets_)
        {
            const auto found = std::find(recorded.begin(), recorded.end(), target);
            if (found == recorded.end())
                return kUnrecorded;
            mask |= std::uint32_t(1) << unsigned(found - recorded.begin());
        }
        return mask;
    }

    bool MultiTargetGoal::isSatisfied(const ompl::base::State *state) const
    {
        // Every target reached, and the tip on one: the motion ends where the last one is reached.
        const auto *space = si_->getStateSpace()->as<NeedleStateSpace>();
        const std::uint32_t mine = spaceMask();
        return mine != kUnrecorded && (NeedleStateSpace::getReached(state) & mine) == mine &&
               (space->targetsAt(NeedleStateSpace::getTipFrame(state).position()) & mine) != 0;
    }

    bool MultiTargetGoal::isSatisfied(const ompl::base::State *state, double *distance) const
    {
        if (distance != nullptr)
            *distance = distanceGoal(state);
        return isSatisfied(state);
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
        if (isSatisfied(state))
            return 0.0;
        const auto *s = state->as<ompl::base::SE3StateSpace::StateType>();
        const Eigen::Vector3d tip(s->getX(), s->getY(), s->getZ());
        const std::uint32_t reached = NeedleStateSpace::getReached(state);
        const std::vector<Eigen::Vector3d> &recorded = si_->getStateSpace()->as<NeedleStateSpace>()->getTargets();
        double farthest = 0.0;
        for (const Eigen::Vector3d &target : targets_)
        {
            const auto found = std::find(recorded.begin(), recorded.end(), target);
            const bool isReached =
                found != recorded.end() && (reached & (std::uint32_t(1) << unsigned(found - recorded.begin()))) != 0;
            if (!isReached)
                farthest = std::max(farthest, (target - tip).norm());
        }
        if (farthest == 0.0)  // all reached, the tip has moved on: the way back to the nearest
            farthest = (targets_[nearestTarget(state)] - tip).norm();
        // A target not reached yet is never within the tolerance of the goal.
        return std::max(farthest, std::nextafter(getThreshold(), std::numeric_limits<double>::infinity()));
    }

    void MultiTargetGoal::sampleGoal(ompl::base::State *state) const
    {
        sampler_->sampleUniform(state);
        const Eigen::Vector3d &target = targets_[nextSample_++ % targets_.size()];
        state->as<ompl::base::SE3StateSpace::StateType>()->setXYZ(target.x(), target.y(), target.z());
        const std::uint32_t mine = spaceMask();
        NeedleStateSpace::setReached(state, mine != kUnrecorded ? mine : 0);
    }

    unsigned int MultiTargetGoal::maxSampleCount() const
    {
        // None while the space records another goal's targets: no state it makes could be this goal's.
        return spaceMask() == kUnrecorded ? 0u : std::numeric_limits<unsigned int>::max();
    }

    void MultiTargetGoal::print(std::ostream &out) const
    {
        out << "Multi-target goal, tolerance " << getThreshold() << ", targets:";
        for (const Eigen::Vector3d &t : targets_)
            out << " (" << t.x() << ", " << t.y() << ", " << t.z() << ")";
        out << std::endl;
    }
}  // namespace needleplan
