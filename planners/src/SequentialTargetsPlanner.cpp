#include "needleplan/planners/SequentialTargetsPlanner.h"

#include "needleplan/geometry/PointSteering.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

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
    }  // namespace

    SequentialTargetsPlanner::SequentialTargetsPlanner(const ob::SpaceInformationPtr &si, InnerAllocator inner,
                                                       const std::string &name)
      : ob::Planner(si, name), inner_(std::move(inner))
    {
        specs_.approximateSolutions = true;
        specs_.directed = true;
        declareParam<double>("stage_time", this, &SequentialTargetsPlanner::setStageTime,
                             &SequentialTargetsPlanner::getStageTime, "0.:1.:10000.");
        declareParam<unsigned>("tree_starts", this, &SequentialTargetsPlanner::setTreeStarts,
                               &SequentialTargetsPlanner::getTreeStarts, "1:100000");
        addPlannerProgressProperty("targets reached INTEGER", [this] { return std::to_string(getTargetsReached()); });
        addPlannerProgressProperty("tissue damage so far REAL", [this] { return fullPrecision(getTissueDamage()); });
    }

    void SequentialTargetsPlanner::clear()
    {
        ob::Planner::clear();
        branches_.clear();
        branchTargets_.clear();
        branchFrom_.clear();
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
        std::vector<int> remaining(targets.size());
        for (std::size_t i = 0; i < remaining.size(); ++i)
            remaining[i] = int(i);
        while (!remaining.empty() && !ptc)
            if (!runStage(ptc, targets, remaining, goal->getThreshold()))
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

    bool SequentialTargetsPlanner::runStage(const ob::PlannerTerminationCondition &ptc,
                                            const std::vector<Eigen::Vector3d> &targets, std::vector<int> &remaining,
                                            double tolerance)
    {
        // The inner planner may work on its own SpaceInformation over the same state space
        // (a control one, for the control planners).
        const ob::PlannerPtr planner = inner_(si_);
        const ob::SpaceInformationPtr &innerSi = planner->getSpaceInformation();
        auto stagePdef = std::make_shared<ob::ProblemDefinition>(innerSi);
        const std::vector<Start> starts = startStates();
        for (const Start &start : starts)
            stagePdef->addStartState(start.state);
        std::vector<Eigen::Vector3d> left;
        for (int t : remaining)
            left.push_back(targets[std::size_t(t)]);
        stagePdef->setGoal(std::make_shared<MultiTargetGoal>(innerSi, left, tolerance));
        planner->setProblemDefinition(stagePdef);
        planner->setup();
        const ob::PlannerTerminationCondition stagePtc =
            stageTime_ > 0.0 ? ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(stageTime_))
                             : ptc;
        if (planner->solve(stagePtc) != ob::PlannerStatus::EXACT_SOLUTION)
            return false;
        const ob::PathPtr path = stagePdef->getSolutionPath();
        og::PathGeometric states(si_);
        if (auto *controls = dynamic_cast<oc::PathControl *>(path.get()))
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
        for (const Start &start : starts)
            if (si_->equalStates(start.state, first))
            {
                from = {start.branch, start.index};
                break;
            }
        const Eigen::Vector3d tip = NeedleStateSpace::getTipFrame(states.getStates().back()).position();
        std::size_t nearest = 0;
        for (std::size_t i = 1; i < left.size(); ++i)
            if ((left[i] - tip).norm() < (left[nearest] - tip).norm())
                nearest = i;
        maxTargetError_ = std::max(maxTargetError_, (left[nearest] - tip).norm());
        damage_ += insertedLength(*path);
        turns_ += spinsOf(*path) + (branches_.empty() ? 0 : 1);
        branches_.push_back(states);
        branchTargets_.push_back(remaining[nearest]);
        branchFrom_.push_back(from);
        remaining.erase(remaining.begin() + std::ptrdiff_t(nearest));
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
                    for (std::size_t i = at + 1; i-- > 0;)
                        motion.append(branches_[std::size_t(on)].getState(unsigned(i)));
                    at = branchFrom_[std::size_t(on)].second;
                    on = branchFrom_[std::size_t(on)].first;
                }
                if (on >= 0)
                    for (std::size_t i = at + 1; i-- > index;)
                        motion.append(branches_[std::size_t(on)].getState(unsigned(i)));
            }
            for (unsigned i = 0; i < branches_[b].getStateCount(); ++i)
                motion.append(branches_[b].getState(i));
        }
        return motion;
    }
}  // namespace needleplan
