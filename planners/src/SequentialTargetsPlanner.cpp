#include "needleplan/planners/SequentialTargetsPlanner.h"

#include "CountParameter.h"

#include "needleplan/Limits.h"
#include "needleplan/geometry/PointSteering.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

namespace needleplan
{
    namespace
    {
        std::string fullPrecision(double value)
        {
            std::ostringstream out;
            out << std::setprecision(17) << value;
            return out.str();
        }

        /** A stage's goal: a state that has reached a target the stage's starts had not. Its
            samples are tip states at those targets (in turn, random orientations). */
        class NewTargetGoal : public ob::GoalSampleableRegion
        {
        public:
            NewTargetGoal(const ob::SpaceInformationPtr &si, std::uint32_t reachedBefore)
              : ob::GoalSampleableRegion(si)
              , space_(*si->getStateSpace()->as<NeedleStateSpace>())
              , before_(reachedBefore)
              , sampler_(si->allocStateSampler())
            {
                setThreshold(space_.getTargetTolerance());
                for (std::size_t i = 0; i < space_.getTargets().size(); ++i)
                    if ((before_ & (std::uint32_t(1) << i)) == 0)
                        left_.push_back(i);
            }
            bool isSatisfied(const ob::State *state) const override
            {
                // A new target, with the tip on it: the stage ends where it reaches the target.
                const std::uint32_t tipOn = space_.targetsAt(NeedleStateSpace::getTipFrame(state).position());
                return (NeedleStateSpace::getReached(state) & tipOn & ~before_) != 0;
            }
            bool isSatisfied(const ob::State *state, double *distance) const override
            {
                if (distance != nullptr)
                    *distance = distanceGoal(state);
                return isSatisfied(state);
            }
            double distanceGoal(const ob::State *state) const override
            {
                if (isSatisfied(state))
                    return 0.0;
                const Eigen::Vector3d tip = NeedleStateSpace::getTipFrame(state).position();
                double nearest = std::numeric_limits<double>::infinity();
                for (std::size_t i : left_)
                    nearest = std::min(nearest, (space_.getTargets()[i] - tip).norm());
                return std::max(nearest, std::nextafter(getThreshold(), std::numeric_limits<double>::infinity()));
            }
            void sampleGoal(ob::State *state) const override
            {
                sampler_->sampleUniform(state);
                const std::size_t target = left_[next_++ % left_.size()];
                const Eigen::Vector3d &at = space_.getTargets()[target];
                state->as<ob::SE3StateSpace::StateType>()->setXYZ(at.x(), at.y(), at.z());
                NeedleStateSpace::setReached(state, before_ | (std::uint32_t(1) << target));
            }
            unsigned int maxSampleCount() const override
            {
                return std::numeric_limits<unsigned int>::max();
            }

        private:
            const NeedleStateSpace &space_;
            std::uint32_t before_;
            std::vector<std::size_t> left_;
            ob::StateSamplerPtr sampler_;
            mutable std::size_t next_{0};  // the inner planners sample from their own thread only
        };

        /** The lowest target set in \e mask. */
        int lowestTarget(std::uint32_t mask)
        {
            int target = 0;
            while (((mask >> unsigned(target)) & 1u) == 0)
                ++target;
            return target;
        }
    }  // namespace

    SequentialTargetsPlanner::SequentialTargetsPlanner(const ob::SpaceInformationPtr &si, InnerAllocator inner,
                                                       const std::string &name)
      : ob::Planner(si, name), inner_(std::move(inner))
    {
        specs_.approximateSolutions = true;
        specs_.directed = true;
        declareParam<double>("stage_time", this, &SequentialTargetsPlanner::setStageTime,
                             &SequentialTargetsPlanner::getStageTime, "0.:1.:10000.");
        detail::declareCountParameter(
            params(), name, "tree_starts", [this](unsigned count) { setTreeStarts(count); },
            [this] { return getTreeStarts(); }, 1, limit::kMaxTreeStarts);
        addPlannerProgressProperty("targets reached INTEGER", [this] { return std::to_string(getTargetsReached()); });
        addPlannerProgressProperty("tissue damage so far REAL", [this] { return fullPrecision(getTissueDamage()); });
        // OMPL's name for the best solution's cost: the damage once every target is reached.
        addPlannerProgressProperty("best cost REAL", [this] {
            const bool all = targetsWanted_.load() > 0 && getTargetsReached() == targetsWanted_.load();
            return fullPrecision(all ? getTissueDamage() : std::numeric_limits<double>::infinity());
        });
    }

    void SequentialTargetsPlanner::setStageTime(double seconds)
    {
        if (!(seconds >= 0.0) || !std::isfinite(seconds))
            throw std::invalid_argument(getName() + ": stage_time must be a finite number >= 0");
        stageTime_ = seconds;
    }

    void SequentialTargetsPlanner::setTreeStarts(unsigned count)
    {
        if (count < 1 || count > limit::kMaxTreeStarts)
            throw std::invalid_argument(getName() + ": tree_starts must be between 1 and " +
                                        std::to_string(limit::kMaxTreeStarts));
        treeStarts_ = count;
    }

    void SequentialTargetsPlanner::clear()
    {
        ob::Planner::clear();
        branches_.clear();
        controlBranches_.clear();
        branchTargets_.clear();
        branchFrom_.clear();
        reached_ = 0;
        targetsReached_ = 0;
        damage_ = 0.0;
        turns_ = 0;
        maxTargetError_ = 0.0;
    }

    ob::PlannerStatus SequentialTargetsPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        const auto *goal = dynamic_cast<const MultiTargetGoal *>(pdef_->getGoal().get());
        if (goal == nullptr)
        {
            OMPL_ERROR("%s: the goal must be a MultiTargetGoal", getName().c_str());
            return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        }
        clear();
        const std::vector<Eigen::Vector3d> &targets = goal->getTargets();
        targetsWanted_ = targets.size();
        std::vector<int> remaining(targets.size());
        for (std::size_t i = 0; i < remaining.size(); ++i)
            remaining[i] = int(i);
        while (!remaining.empty() && !ptc)
            if (!runStage(ptc, remaining))
                break;
        if (branches_.empty())
            return ob::PlannerStatus::TIMEOUT;
        const bool approximate = !remaining.empty();
        double gap = 0.0;
        if (approximate)
        {
            const Eigen::Vector3d tip = NeedleStateSpace::getTipFrame(branches_.back().getStates().back()).position();
            gap = std::numeric_limits<double>::infinity();
            for (int t : remaining)
                gap = std::min(gap, (targets[std::size_t(t)] - tip).norm());
        }
        pdef_->addSolutionPath(std::make_shared<og::PathGeometric>(wholeMotion()), approximate, gap, getName());
        return {true, approximate};
    }

    std::vector<SequentialTargetsPlanner::Start> SequentialTargetsPlanner::startStates() const
    {
        std::vector<Start> starts;
        if (branches_.empty())
        {
            for (unsigned i = 0; i < pdef_->getStartStateCount(); ++i)
                starts.push_back({pdef_->getStartState(i), -1, i});
            return starts;
        }
        // The channel the needle can retract along: the last branch, then each branch it grew
        // from, up to where the next one left it.
        std::vector<Start> channel;
        int on = int(branches_.size()) - 1;
        std::size_t upTo = branches_.back().getStateCount() - 1;
        while (on >= 0)
        {
            for (std::size_t i = 0; i <= upTo; ++i)
                channel.push_back({branches_[std::size_t(on)].getState(unsigned(i)), on, i});
            upTo = branchFrom_[std::size_t(on)].second;
            on = branchFrom_[std::size_t(on)].first;
        }
        const std::size_t stride = std::max<std::size_t>(1, (channel.size() + treeStarts_ - 1) / treeStarts_);
        for (std::size_t k = 0; k < channel.size(); k += stride)
            starts.push_back(channel[k]);
        return starts;
    }

    bool SequentialTargetsPlanner::runStage(const ob::PlannerTerminationCondition &ptc, std::vector<int> &remaining)
    {
        // The inner planner may work on its own SpaceInformation over the same state space
        // (a control one, for the control planners).
        const ob::PlannerPtr planner = inner_(si_);
        const ob::SpaceInformationPtr &innerSi = planner->getSpaceInformation();
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        auto stagePdef = std::make_shared<ob::ProblemDefinition>(innerSi);
        const std::vector<Start> starts = startStates();
        // Each start has reached what the needle has reached so far, wherever it is on the channel.
        ob::ScopedState<> start(si_);
        for (const Start &s : starts)
        {
            si_->copyState(start.get(), s.state);
            NeedleStateSpace::setReached(start.get(), reached_);
            stagePdef->addStartState(start);
        }
        stagePdef->setGoal(std::make_shared<NewTargetGoal>(innerSi, reached_));
        planner->setProblemDefinition(stagePdef);
        planner->setup();
        const ob::PlannerTerminationCondition stagePtc =
            stageTime_ > 0.0 ? ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(stageTime_))
                             : ptc;
        if (planner->solve(stagePtc) != ob::PlannerStatus::EXACT_SOLUTION)
            return false;
        const ob::PathPtr path = stagePdef->getSolutionPath();
        og::PathGeometric states(si_);
        auto *controls = dynamic_cast<oc::PathControl *>(path.get());
        if (controls != nullptr)
        {
            oc::PathControl dense(*controls);
            dense.interpolate();  // every propagation step: the channel's states
            states = dense.asGeometric();
        }
        else
            states = *path->as<og::PathGeometric>();

        // Which start it grew from: the branch and state the needle retracts to.
        const ob::State *first = states.getState(0);
        std::pair<int, std::size_t> from{-1, 0};
        for (const Start &s : starts)
            if (space.SE3StateSpace::equalStates(s.state, first))
            {
                from = {s.branch, s.index};
                break;
            }
        const ob::State *end = states.getStates().back();
        const int target = lowestTarget(NeedleStateSpace::getReached(end) &
                                        space.targetsAt(NeedleStateSpace::getTipFrame(end).position()) & ~reached_);
        const Eigen::Vector3d tip = NeedleStateSpace::getTipFrame(end).position();
        maxTargetError_ = std::max(maxTargetError_, (space.getTargets()[std::size_t(target)] - tip).norm());
        damage_ = damage_ + insertedLength(*path);
        turns_ += spinsOf(*path) + (branches_.empty() ? 0 : 1);
        branches_.push_back(states);
        controlBranches_.push_back(controls != nullptr ? 1 : 0);
        branchTargets_.push_back(target);
        branchFrom_.push_back(from);
        reached_ |= std::uint32_t(1) << unsigned(target);
        remaining.erase(std::find(remaining.begin(), remaining.end(), target));
        ++targetsReached_;
        return true;
    }

    double SequentialTargetsPlanner::insertedLength(const ob::Path &path) const
    {
        if (const auto *controls = dynamic_cast<const oc::PathControl *>(&path))
        {
            double length = 0.0;
            for (unsigned i = 0; i < controls->getControlCount(); ++i)
            {
                const double *u = controls->getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values;
                length += std::max(0.0, u[NeedleControlSpace::INSERTION_SPEED]) * controls->getControlDuration(i);
            }
            return length;
        }
        return path.length();  // NeedleStateSpace: the arc length of each steering edge
    }

    std::size_t SequentialTargetsPlanner::spinsOf(const ob::Path &path) const
    {
        std::size_t spins = 0;
        if (const auto *controls = dynamic_cast<const oc::PathControl *>(&path))
        {
            for (unsigned i = 0; i < controls->getControlCount(); ++i)
            {
                const double *u = controls->getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values;
                spins += std::abs(u[NeedleControlSpace::SPIN_RATE]) * controls->getControlDuration(i) > 1e-12 ? 1 : 0;
            }
            return spins;
        }
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        const auto &edges = *path.as<og::PathGeometric>();
        for (unsigned i = 0; i + 1 < edges.getStateCount(); ++i)
        {
            const PointSteering steering =
                steerTowards(NeedleStateSpace::getTipFrame(edges.getState(i)),
                             NeedleStateSpace::getTipFrame(edges.getState(i + 1)).position(), space.getRadius(),
                             space.isDutyCycled());
            spins += std::abs(steering.spin) > 1e-12 ? 1 : 0;
        }
        return spins;
    }

    void SequentialTargetsPlanner::appendRetraction(og::PathGeometric &motion, std::size_t branch, std::size_t from,
                                                    std::size_t to) const
    {
        // A geometric planner's edge is a spin, then an insertion from the spun pose: going back
        // is a retraction to that pose, then the spin undone, two motions with the pose between
        // them. (A control planner's states are steps of a screw, spinning while inserting.)
        const og::PathGeometric &states = branches_[branch];
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        ob::ScopedState<> spun(si_);
        for (std::size_t i = from + 1; i-- > to;)
        {
            const ob::State *state = states.getState(unsigned(i));
            if (i < from && !controlBranches_[branch])
            {
                TipFrame frame = NeedleStateSpace::getTipFrame(state);
                const Eigen::Vector3d next = NeedleStateSpace::getTipFrame(states.getState(unsigned(i + 1))).position();
                frame.spin(steerTowards(frame, next, space.getRadius(), space.isDutyCycled()).spin);
                si_->copyState(spun.get(), state);
                NeedleStateSpace::setTipFrame(spun.get(), frame);
                motion.append(spun.get());
            }
            motion.append(state);
        }
    }

    og::PathGeometric SequentialTargetsPlanner::wholeMotion() const
    {
        // Each branch after the first begins with a retraction from the last tip back along
        // the channel: down the branches the tip is on to the state the branch grew from.
        og::PathGeometric motion(si_);
        for (std::size_t b = 0; b < branches_.size(); ++b)
        {
            if (b > 0)
            {
                int on = int(b) - 1;
                std::size_t at = branches_[std::size_t(on)].getStateCount() - 1;
                const auto [target, index] = branchFrom_[b];
                // Up the chain of branches from the tip until the one the new branch starts on.
                while (on != target && on >= 0)
                {
                    appendRetraction(motion, std::size_t(on), at, 0);
                    at = branchFrom_[std::size_t(on)].second;
                    on = branchFrom_[std::size_t(on)].first;
                }
                if (on >= 0)
                    appendRetraction(motion, std::size_t(on), at, index);
            }
            for (unsigned i = 0; i < branches_[b].getStateCount(); ++i)
                motion.append(branches_[b].getState(i));
        }
        // Along the whole motion the targets reached add up (a branch's own states only know
        // the branch's).
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        std::uint32_t reached = 0;
        for (ob::State *state : motion.getStates())
        {
            reached |= space.targetsAt(NeedleStateSpace::getTipFrame(state).position());
            NeedleStateSpace::setReached(state, reached);
        }
        return motion;
    }
}  // namespace needleplan
