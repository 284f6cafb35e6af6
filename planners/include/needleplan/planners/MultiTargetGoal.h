#ifndef NEEDLEPLAN_PLANNERS_MULTI_TARGET_GOAL_H
#define NEEDLEPLAN_PLANNERS_MULTI_TARGET_GOAL_H

#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <vector>

namespace needleplan
{
    /** \brief A set of target points for the needle tip, with a tolerance: reached when the tip
        has been at every one of them.

        The goal gives the state space (a NeedleStateSpace) its targets (NeedleStateSpace::
        setTargets), so every state records the targets its path has reached; a state satisfies
        the goal when it has reached all of them, in any order, within the tolerance (at least
        1e-9 R). That is the goal for every planner: MultiTargetInsertionPlanner reaches every
        target exactly in the order it finds best, and a stock planner's path satisfies it only
        if it reached every target too. With ArcMotionValidator (which the multi-target planner
        installs), no path simplification can drop a target. Goal samples are tip states at the
        targets, in turn, with uniformly random orientations and every target reached. Targets
        are numbered from 1 in the order given, as in plan files (bit i - 1 of the mask).
        A later goal on the same space sets the space's targets to its own: this goal then reads
        its targets' bits where the space records them, and a target the space no longer
        records counts as not reached (never a state satisfied by another goal's targets). */
    class MultiTargetGoal : public ompl::base::GoalSampleableRegion
    {
    public:
        /** \brief The goal of reaching \e targets (1 to NeedleStateSpace::kMaxTargets, finite),
            each within \e tolerance (>= 0); sets them as the targets \e si's space records. */
        MultiTargetGoal(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector3d> targets,
                        double tolerance);

        /** \brief The targets, in their given order. */
        const std::vector<Eigen::Vector3d> &getTargets() const
        {
            return targets_;
        }
        /** \brief The index of the target nearest to the tip of \e state. */
        std::size_t nearestTarget(const ompl::base::State *state) const;
        /** \brief True if \e state has reached every target and its tip is on one. */
        bool isSatisfied(const ompl::base::State *state) const override;
        /** \brief As isSatisfied; \e distance (if not null) gets distanceGoal(). */
        bool isSatisfied(const ompl::base::State *state, double *distance) const override;
        /** \brief 0 once every target is reached; otherwise the distance from the tip to the
            farthest target not reached yet (a lower bound on the tip's way still to go), and
            always more than the tolerance. */
        double distanceGoal(const ompl::base::State *state) const override;
        void print(std::ostream &out) const override;
        /** \brief A tip state at the next target (in turn) with a random orientation. */
        void sampleGoal(ompl::base::State *state) const override;
        /** \brief Unbounded: every orientation at a target is a goal state (0 while the space
            records another goal's targets). */
        unsigned int maxSampleCount() const override;

    private:
        /** The bits of this goal's targets in the masks the space's states record, or
            kUnrecorded if the space does not record one of them (another goal set its targets). */
        std::uint32_t spaceMask() const;
        static constexpr std::uint32_t kUnrecorded = 0;

        std::vector<Eigen::Vector3d> targets_;
        ompl::base::StateSamplerPtr sampler_;
        mutable std::atomic<std::size_t> nextSample_{0};
    };
}  // namespace needleplan

#endif
