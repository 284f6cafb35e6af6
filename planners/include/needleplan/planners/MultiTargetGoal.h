#ifndef NEEDLEPLAN_PLANNERS_MULTI_TARGET_GOAL_H
#define NEEDLEPLAN_PLANNERS_MULTI_TARGET_GOAL_H

#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include <Eigen/Core>
#include <vector>

namespace needleplan
{
    /** \brief A set of target points for the needle tip, with a tolerance.

        As an OMPL goal region, a state satisfies it when its tip lies within the tolerance of
        any target (so single-goal planners reach one target); goal samples are tip states at
        the targets, in turn, with uniformly random orientations. MultiTargetInsertionPlanner reads
        the whole set and reaches every target, in the order it finds best, exactly. Targets are
        numbered from 1 in the order given, as in plan files. */
    class MultiTargetGoal : public ompl::base::GoalSampleableRegion
    {
    public:
        /** \brief The goal of reaching \e targets (at least one, finite), each within \e tolerance (>= 0). */
        MultiTargetGoal(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector3d> targets,
                        double tolerance);

        /** \brief The targets, in their given order. */
        const std::vector<Eigen::Vector3d> &getTargets() const
        {
            return targets_;
        }
        /** \brief The index of the target nearest to the tip of \e state. */
        std::size_t nearestTarget(const ompl::base::State *state) const;
        /** \brief Distance from the tip of \e state to the nearest target. */
        double distanceGoal(const ompl::base::State *state) const override;
        void print(std::ostream &out) const override;
        /** \brief A tip state at the next target (in turn) with a random orientation. */
        void sampleGoal(ompl::base::State *state) const override;
        /** \brief Unbounded: every orientation at a target is a goal state. */
        unsigned int maxSampleCount() const override;

    private:
        std::vector<Eigen::Vector3d> targets_;
        ompl::base::StateSamplerPtr sampler_;
        mutable std::size_t nextSample_{0};
    };
}  // namespace needleplan

#endif
