#ifndef NEEDLEPLAN_PLANNERS_SEQUENTIAL_TARGETS_PLANNER_H
#define NEEDLEPLAN_PLANNERS_SEQUENTIAL_TARGETS_PLANNER_H

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief A multi-target, single-puncture baseline built from any stock OMPL planner, the way
        a user would extend one: the inner planner reaches one target (any) from the start
        states (the ports); then, from any state of the insertion so far (the needle retracts
        there along its channel and goes on), another one; and so on until every target of the
        MultiTargetGoal is reached. The answer is one puncture and a tree of paths; its tissue
        damage is the total length inserted (retraction costs nothing).

        The inner planner works on this planner's SpaceInformation or on its own over the same
        state space: a control planner (control::RRT, SST, KPIECE1, EST, PDST) on a
        control::SpaceInformation with the needle's control space, a geometric one
        (geometric::RRT with the needle's arc steering) on the geometric one. The answer is a
        PathGeometric of tip states in every case, so OMPL's geometric Benchmark runs it: with a
        geometric inner planner the needle's motions (each way back a retraction, then the spin
        undone), so it passes check() and its length() is the damage; with a control one the
        propagator's screw steps, which are no geometric primitive (use getTissueDamage()). Each
        stage gets the time left, or at most stage_time seconds when that parameter is > 0 (for
        planners like SST that use all the time they get). Targets count as reached within the
        goal's tolerance. */
    class SequentialTargetsPlanner : public ompl::base::Planner
    {
    public:
        /** \brief Makes the inner planner for one stage. */
        using InnerAllocator = std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr &)>;

        /** \brief A baseline named \e name that runs planners made by \e inner. */
        SequentialTargetsPlanner(const ompl::base::SpaceInformationPtr &si, InnerAllocator inner,
                                 const std::string &name);

        /** \brief Reaches the targets one by one until all are or \e ptc fires. */
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        using ompl::base::Planner::solve;
        void clear() override;

        /** \brief Most seconds per stage (0: no limit of its own; a negative or non-finite value
            is refused with std::invalid_argument, so that setParam() returns false). */
        void setStageTime(double seconds);
        /** \brief Most seconds per stage. */
        double getStageTime() const
        {
            return stageTime_;
        }
        /** \brief Most states of the insertion offered as starts to a later stage (1 to 100000;
            others are refused with std::invalid_argument). */
        void setTreeStarts(unsigned count);
        /** \brief Most states of the insertion offered as starts. */
        unsigned getTreeStarts() const
        {
            return treeStarts_;
        }

        /** \brief The total length inserted so far. */
        double getTissueDamage() const
        {
            return damage_.load();
        }
        /** \brief Targets reached so far. */
        std::size_t getTargetsReached() const
        {
            return targetsReached_.load();
        }
        /** \brief Spins in the plan: one per inner path edge that turns the bevel, one per later branch. */
        std::size_t getTurns() const
        {
            return turns_;
        }
        /** \brief Largest distance from a branch's end to the target it reached. */
        double getMaxTargetError() const
        {
            return maxTargetError_;
        }
        /** \brief Each branch's tip states, first state on the insertion before it (or a port). */
        const std::vector<ompl::geometric::PathGeometric> &getBranches() const
        {
            return branches_;
        }
        /** \brief The target (index from 0) each branch reached. */
        const std::vector<int> &getBranchTargets() const
        {
            return branchTargets_;
        }

    private:
        /** A state the next stage may start from: on branch \e branch at \e index (-1: a port). */
        struct Start
        {
            const ompl::base::State *state;
            int branch;
            std::size_t index;
        };
        bool runStage(const ompl::base::PlannerTerminationCondition &ptc, std::vector<int> &remaining);
        std::vector<Start> startStates() const;
        double insertedLength(const ompl::base::Path &path) const;
        std::size_t spinsOf(const ompl::base::Path &path) const;
        ompl::geometric::PathGeometric wholeMotion() const;
        /** Appends to \e motion the retraction along branch \e branch from its state \e from
            back to its state \e to, each state on the way included. */
        void appendRetraction(ompl::geometric::PathGeometric &motion, std::size_t branch, std::size_t from,
                              std::size_t to) const;

        InnerAllocator inner_;
        double stageTime_{0.0};
        unsigned treeStarts_{64};
        std::vector<ompl::geometric::PathGeometric> branches_;
        std::vector<char> controlBranches_;  // by branch: found by a control planner (screw motions)
        std::vector<int> branchTargets_;
        std::vector<std::pair<int, std::size_t>> branchFrom_;  // (branch, state index); (-1, port) for the first
        std::uint32_t reached_{0};                 // the targets reached so far, as NeedleStateSpace records them
        std::atomic<std::size_t> targetsReached_{0};  // read by the progress properties
        std::atomic<std::size_t> targetsWanted_{0};
        std::atomic<double> damage_{0.0};
        std::size_t turns_{0};
        double maxTargetError_{0.0};
    };
}  // namespace needleplan

#endif
