#ifndef NEEDLEPLAN_PLANNERS_MULTI_TARGET_INSERTION_PLANNER_H
#define NEEDLEPLAN_PLANNERS_MULTI_TARGET_INSERTION_PLANNER_H

#include "needleplan/plan/InsertionChain.h"
#include "needleplan/plan/Plan.h"
#include "needleplan/plan/PortGrid.h"
#include "needleplan/Limits.h"
#include "needleplan/search/SearchSettings.h"

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace needleplan
{
    class ArcValidator;
    class NeedleStateSpace;
    class MultiTargetSearch;
    class PortSweep;

    /** \brief The paper's insert-retract-turn planner as an OMPL planner: one skin puncture,
        every target of a MultiTargetGoal reached exactly, least tissue damage (total inserted
        length) over the candidate ports, target orders and first-arc rotations.

        Inputs: the state space must be a NeedleStateSpace (its radius is the needle's, its
        position bounds are the tissue box). The goal is a MultiTargetGoal (a GoalState's
        orientation is not one the needle can choose, and a GoalStates is met by any one of its
        states, so both get UNRECOGNIZED_GOAL_TYPE). The candidate ports are the grid of a port
        region set with setPortRegion() (the skin rectangle of docs/format.md, whose z is the
        skin plane); without one, the positions of the problem's start states (their
        orientations are not used: the first arc fixes the heading). Every arc is checked
        through the SpaceInformation's state validity checker (SpaceInformationArcValidator).
        With the parameter steering = bounded_curvature (a duty-cycled NeedleStateSpace) every
        insertion is the shortest path of curvature at most 1/R from where it starts, an arc and
        a straight piece (docs/algorithms.md).
        setup() installs a TissueDamageObjective on the problem definition when it has no
        objective, and an ArcMotionValidator on a SpaceInformation that has OMPL's default
        DiscreteMotionValidator, so that OMPL's path simplifiers keep the plan executable.

        Anytime and optimizing: solve() searches ports coarse to fine, each port's orders and
        arcs exactly, until every port is searched, the termination condition fires (it is
        honoured inside a port too, within a few milliseconds) or a plan meets the objective's
        cost threshold. A plan reaching every target is an EXACT_SOLUTION as soon as one is
        found (the progress properties and the log say over how many ports it is optimised);
        calling solve() again resumes the optimisation, and once every port is searched the plan
        is the optimum of the grid. A new problem definition, goal or parameter starts a new
        search. The solution path holds tip states along the whole motion, insertions,
        retractions and spins; its length and its cost under TissueDamageObjective are the
        plan's tissue damage; getPlan() gives the executable plan of docs/format.md.

        Every setter of a parameter (declareParam) refuses a value outside the parameter's range
        with std::invalid_argument and keeps the old one, so that OMPL's setParam() returns false.

        @par External documentation
        The multi-target, single-puncture insert-retract-turn planning of Algorithms 1 and 2
        and their reachability tori, from the paper "A new geometry-based plan for inserting
        flexible needles to reach multiple targets" (see docs/algorithms.md for what needleplan
        adds: trees of arcs, exact order searches, intermediate turns, clinical limits). */
    class MultiTargetInsertionPlanner : public ompl::base::Planner
    {
    public:
        /** \brief The planner for \e si. */
        explicit MultiTargetInsertionPlanner(const ompl::base::SpaceInformationPtr &si);
        ~MultiTargetInsertionPlanner() override;

        /** \brief Searches until every port is searched or \e ptc fires (see the class notes). */
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        using ompl::base::Planner::solve;
        void clear() override;
        void setup() override;
        /** \brief Sets the problem; the next solve() starts a new search. */
        void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /** \brief Sets the candidate ports to the grid \e ports (heading into increasing z). */
        void setPortRegion(const PortGrid &ports);
        /** \brief Uses the start states as candidate ports again. */
        void clearPortRegion();
        /** \brief The port region, if one is set. */
        const std::optional<PortGrid> &getPortRegion() const
        {
            return portRegion_;
        }

        /** \brief N12: first arcs tried per port and order (>= 1). */
        void setRotationSamples(unsigned samples);
        /** \brief N12. */
        unsigned getRotationSamples() const
        {
            return settings_.rotationSamples;
        }
        /** \brief Turns the reachability-tori pre-filter on or off (it never changes a result). */
        void setReachabilityFilter(bool on);
        /** \brief Whether the pre-filter is on. */
        bool getReachabilityFilter() const
        {
            return settings_.reachabilityFilter;
        }
        /** \brief Lets later arcs start on any arc the needle can retract to (a tree of arcs, the
            default) or only on the arc just inserted (the paper's pattern). */
        void setTreeOfArcs(bool on);
        /** \brief Whether the search grows a tree of arcs. */
        bool getTreeOfArcs() const
        {
            return settings_.treeOfArcs;
        }
        /** \brief How each insertion bends: "constant_curvature" (the default, the paper's arcs)
            or "bounded_curvature" (any curvature up to 1/R: each insertion the shortest CS path
            from where it starts; the state space must then be duty-cycled). An unknown name is
            refused (std::invalid_argument) and leaves the setting as it was. */
        void setSteering(const std::string &name);
        /** \brief The steering's name. */
        std::string getSteering() const
        {
            return steeringName(settings_.steering);
        }
        /** \brief The target-order search: "auto" (the default: exhaustive up to 5 targets,
            branch and bound up to 8, beam beyond), "exhaustive", "branch_and_bound" or "beam".
            An unknown name is refused (std::invalid_argument) and leaves the setting as it was. */
        void setOrderSearch(const std::string &name);
        /** \brief The target-order search's name. */
        std::string getOrderSearch() const;
        /** \brief Partial chains the beam search keeps per depth (>= 1). */
        void setBeamWidth(unsigned width);
        /** \brief Partial chains the beam search keeps per depth. */
        unsigned getBeamWidth() const
        {
            return settings_.beamWidth;
        }
        /** \brief Worker threads (0: one per hardware thread); above 1 the validity checker must be thread-safe. */
        void setThreads(unsigned threads);
        /** \brief Worker threads. */
        unsigned getThreads() const
        {
            return settings_.threads;
        }
        /** \brief Intermediate turns allowed per target (0: single arcs; the paper's section 5.3). */
        void setIntermediateTurns(unsigned turns);
        /** \brief Intermediate turns allowed per target. */
        unsigned getIntermediateTurns() const
        {
            return settings_.maxIntermediateTurns;
        }
        /** \brief First arcs per port and waypoint before an intermediate turn (>= 1). */
        void setIntermediateRotations(unsigned rotations);
        /** \brief First arcs per port and waypoint before an intermediate turn. */
        unsigned getIntermediateRotations() const
        {
            return settings_.intermediateRotations;
        }
        /** \brief Refines the grid's optimum off the grid once every port is searched
            (refineGridOptimum; needs a port region). */
        void setRefine(bool on);
        /** \brief Whether the optimum is refined off the grid. */
        bool getRefine() const
        {
            return refine_;
        }
        /** \brief Every search setting at once, as searchSettingsFor() translates a problem's
            (order search, beam width, tree of arcs, intermediate turns and their waypoints,
            clinical limits); its progress callback is not used. */
        void setSearchSettings(const SearchSettings &settings);
        /** \brief The search settings (orderSearch: the one requested, or the automatic
            choice for the goal's targets once solve() has run). */
        const SearchSettings &getSearchSettings() const
        {
            return settings_;
        }

        /** \brief Ports along x of the port region (>= 1; 1 needs a range of zero width). */
        void setPortGridX(unsigned nx);
        /** \brief Ports along x. */
        unsigned getPortGridX() const;
        /** \brief Ports along y of the port region. */
        void setPortGridY(unsigned ny);
        /** \brief Ports along y. */
        unsigned getPortGridY() const;

        /** \brief The plan found (feasible false, with a reason, until one is). */
        const Plan &getPlan() const
        {
            return plan_;
        }
        /** \brief The geometry of the plan found, if any. */
        const std::optional<InsertionChain> &getInsertionChain() const
        {
            return chain_;
        }
        /** \brief Ports searched so far; safe to read from any thread while solve() runs. */
        std::size_t getPortsSearched() const
        {
            return portsSearched_.load();
        }
        /** \brief Number of candidate ports (0 before the first solve()); safe to read at any time. */
        std::size_t getPortCount() const
        {
            return portCount_.load();
        }
        /** \brief Least tissue damage found so far (+infinity if none); safe to read at any time. */
        double getBestDamage() const
        {
            return bestDamage_.load();
        }
        /** \brief The best plan's cost under the problem's objective (+infinity if none yet):
            its tissue damage, as the search goes, under a TissueDamageObjective; under any other
            objective its path's cost, known when solve() returns. Safe to read at any time. */
        double getBestCost() const
        {
            return bestCost_.load();
        }

    private:
        /** Builds the search from the problem definition; false (with an OMPL error) if unusable. */
        /** Sets the port region's count \e count (and the kept one, \e kept) to \e value, for
            parameter \e name: refused unless the region stays valid. */
        void setPortCount(const char *name, std::size_t PortGrid::*count, std::size_t &kept, unsigned value);
        /** Declares the count parameter \e name (a whole number in [\e lo, \e hi], read strictly). */
        void declareCount(const std::string &name, void (MultiTargetInsertionPlanner::*set)(unsigned),
                          unsigned (MultiTargetInsertionPlanner::*get)() const, long long lo, long long hi);
        bool prepare(ompl::base::PlannerStatus &failure);
        /** False, with \e failure INVALID_START or INVALID_GOAL and an error, if there is no
            port, a start state (the ports without a region) or a target lies outside the space's
            bounds, or a target is not deeper than the port region's plane. */
        bool validPlaces(const NeedleStateSpace &space, const std::vector<Eigen::Vector3d> &targets,
                         const std::vector<Eigen::Vector3d> &ports, ompl::base::PlannerStatus &failure) const;
        /** True if the search was built for another goal or other ports than the problem's now. */
        bool problemChanged() const;
        /** The candidate ports of the problem as it is now. */
        std::vector<Eigen::Vector3d> candidatePorts() const;
        /** True once the best plan meets the objective's cost threshold. */
        bool thresholdMet() const;
        void adoptBest();
        std::shared_ptr<ompl::geometric::PathGeometric> pathOf(const Plan &plan) const;
        void resetSearch();
        /** Rebuilds the tree of arcs getPlannerData() exports. */
        void buildTree(const InsertionChain &chain);
        void freeTreeStates();

        /** A piece of arc between two tree vertices. */
        struct TreeEdge
        {
            std::size_t from, to;
            double length;
        };

        std::optional<PortGrid> portRegion_;
        SearchSettings settings_;  // its orderSearch is orderSearch_, resolved for the goal's targets
        std::optional<OrderSearch> orderSearch_;  // unset: automatic
        bool refine_{defaults::kRefine};
        std::size_t gridX_{41}, gridY_{41};

        std::unique_ptr<ArcValidator> validator_;
        std::unique_ptr<MultiTargetSearch> search_;
        std::unique_ptr<PortSweep> sweep_;
        std::optional<InsertionChain> chain_;
        std::optional<InsertionChain> refined_;  // the grid optimum refined, once
        Plan plan_;
        std::atomic<double> bestDamage_;
        std::atomic<double> bestCost_;
        /** The objective's cost is the tissue damage (a TissueDamageObjective). */
        std::atomic<bool> costIsDamage_{true};
        std::atomic<std::size_t> portsSearched_{0}, portCount_{0};
        std::vector<Eigen::Vector3d> searchedTargets_, searchedPorts_;  // what the search was built for
        std::vector<ompl::base::State *> treeStates_;
        std::vector<TreeEdge> treeEdges_;
        std::vector<std::size_t> treeTargets_;
    };
}  // namespace needleplan

#endif
