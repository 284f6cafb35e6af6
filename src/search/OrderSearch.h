#ifndef NEEDLEPLAN_SRC_SEARCH_ORDER_SEARCH_H
#define NEEDLEPLAN_SRC_SEARCH_ORDER_SEARCH_H

// Internal to the search: the order searches beyond the exhaustive one, at one port. Not installed.

#include "CandidateTree.h"
#include "ChainStates.h"
#include "StopPoll.h"
#include "TurnCache.h"

#include "needleplan/search/MultiTargetSearch.h"

#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace needleplan::detail
{
    /** Best chains from one port over every order (or one fixed order), depth first over the
        order and the arcs together. A branch is cut when its damage plus the bound on the damage
        still to come (remainingDamageBound) cannot beat the best chain found so far; siblings are
        tried in increasing order of that sum, so good chains come early and cut the most. Paths
        through waypoints that provably cost more than the best so far are not built. A valid
        chain's state (ChainState) is kept: a later chain in the same state that costs more is
        not grown, since each of its completions costs more than the same completion of the
        first (without a node budget, where what is grown decides the answer). */
    class BranchAndBound
    {
    public:
        /** A search from \e port that returns early, with the best found so far, once \e stop says so. */
        BranchAndBound(const ChainGrowth &growth, const Eigen::Vector3d &port, const std::vector<double> &rotations,
                       const StopRequest &stop = {});

        /** Every solve() starts from \e incumbent (a valid chain, e.g. the beam's) if given:
            only strictly better chains replace it. */
        void setIncumbent(const std::optional<InsertionChain> &incumbent);
        /** Stops after \e nodes expansions (the answer is then the best found, not proven optimal). */
        void setNodeBudget(std::size_t nodes)
        {
            nodeBudget_ = nodes;
        }
        /** Searches every order, or only \e order if given; each call is a new search. */
        BestChains solve(const std::vector<int> *order = nullptr);
        /** True if the last solve() ran out of its node budget or was stopped. */
        bool exhausted() const
        {
            return expanded_ > nodeBudget_ || stop_.stopped();
        }
        /** True if the last solve() was stopped by its StopRequest. */
        bool stopped() const
        {
            return stop_.stopped();
        }
        /** True if the last solve() met a valid complete chain, other than its best, of the
            same damage (a tie); only meaningful if it was neither stopped nor out of budget. */
        bool tiedBest() const
        {
            return tiedBest_;
        }
        /** The same for its best chain of the paper's pattern, where it searches for one. */
        bool tiedPattern() const
        {
            return tiedPattern_;
        }
        /** The chains the last solve() did not grow as a cheaper one was met in their state. */
        std::size_t mergedAway() const
        {
            return mergedAway_;
        }
        /** True if solve() searches for the best chain of the paper's pattern beside the best. */
        bool wantsPattern() const;

    private:
        void startFromIncumbent();
        bool prunable(int node, double key) const;
        /** Records a tie if the complete chain ending at \e node is valid and as cheap as the best. */
        void noteTie(int node);
        bool blocked(int node) const;
        /** True if chains at \e depth are compared by state (SearchSettings::mergeStatesFrom,
            and checks that are closed forms). */
        bool mergesAt(std::size_t depth) const;
        /** False if the chain ending at \e node, in \e state, need not be grown: a cheaper one
            was met in its state, or an arc of it is refused; else keeps its state. */
        bool admitState(int node, const ChainState &state);
        /** True if a valid chain met in \e state is cheaper than the chain ending at \e node
            for every best it could still become (the best, and the best of the pattern). */
        bool dominated(const ChainState &state, int node);
        /** Grows the chain ending at \e node at \e depth (a root at 0, towards \e rootSecond). */
        void descend(int node, std::size_t depth, int rootSecond = -1);
        void offerLeaf(int node);
        struct Level;
        /** \e level's children within the spin limit with their keys, in increasing key (ties in
            the order grown), into its ranked list; those that cost the best so far or more are
            left out, but for \e complete chains (ties are noted among them). */
        void rankChildren(Level &level, bool complete);

        const ChainGrowth &growth_;
        Eigen::Vector3d port_;
        const std::vector<double> &rotations_;
        StopPoll stop_;
        std::optional<InsertionChain> incumbent_;
        const std::vector<int> *order_{nullptr};
        CandidateTree tree_;
        /** The turning points found on the arcs of the branches being grown. */
        TurnCache turns_;
        /** The states of the valid chains grown so far. */
        ChainStateTable states_;
        ChainStates stateHashes_;
        /** descend()'s lists at each depth, kept between calls. */
        struct Level
        {
            std::vector<int> children;
            std::vector<ArcTurns::Turn *> turns;  // by child: the turn it leaves at, if kept
            std::vector<std::pair<double, int>> ranked;
        };
        std::vector<Level> levels_;
        double best_{std::numeric_limits<double>::infinity()};
        double bestPattern_{std::numeric_limits<double>::infinity()};
        bool tiedBest_{false};
        bool tiedPattern_{false};
        BestChains found_;
        static constexpr std::size_t kNoBudget = std::numeric_limits<std::size_t>::max();
        std::size_t nodeBudget_{kNoBudget};
        std::size_t expanded_{0};
        std::size_t mergedAway_{0};
    };

    /** The beam search: all first arcs of every (first, second) target pair, then depth by
        depth the \e width partial chains of least damage plus remainingDamageBound, each
        checked by the validator when it enters the beam. Returns the best complete chain, or
        nothing if none is found or \e stop said stop first. */
    std::optional<InsertionChain> beamSearch(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                             const std::vector<double> &rotations, unsigned width,
                                             const StopRequest &stop = {});

    /** Local improvement of \e start: the best chain for its own order, then for each order one
        move or swap of targets away, taking the first that is better, until none is (each
        order's search cut at \e nodeBudget expansions), or \e stop says stop (the best so far). */
    InsertionChain improveOrder(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                const std::vector<double> &rotations, InsertionChain start, std::size_t nodeBudget,
                                const StopRequest &stop = {});
}  // namespace needleplan::detail

#endif
