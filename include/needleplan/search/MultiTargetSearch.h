#ifndef NEEDLEPLAN_SEARCH_MULTI_TARGET_SEARCH_H
#define NEEDLEPLAN_SEARCH_MULTI_TARGET_SEARCH_H

#include "needleplan/plan/InsertionChain.h"
#include "needleplan/search/ArcValidator.h"
#include "needleplan/search/DamageMaps.h"
#include "needleplan/search/SearchSettings.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace needleplan
{
    /** \brief The result of a search over a port grid. */
    struct SearchResult
    {
        /** \brief Damage maps per order and their minimum. */
        DamageMaps maps;
        /** \brief The least-damage chain over all ports and orders, if any. */
        std::optional<InsertionChain> best;
        /** \brief Index of the best port in maps.grid (valid if best). */
        std::size_t bestPort{0};
        /** \brief The least-damage chain of the paper's pattern over all ports and orders (only
            if SearchSettings::alsoPattern). */
        std::optional<InsertionChain> bestPattern;
    };

    /** \brief The best chain from one port for one order, and the best in the paper's
        pattern (each arc starting on the one before); the two are the same without a tree. */
    struct BestChains
    {
        /** \brief The least-damage chain. */
        std::optional<InsertionChain> best;
        /** \brief The least-damage chain of the paper's pattern (only if SearchSettings::alsoPattern). */
        std::optional<InsertionChain> pattern;
    };

    /** \brief The paper's Algorithm 1 with the exact one-dimensional Algorithm 2: for every
        target order and port, N12 first arcs rotated about the port-to-first-target chord; on
        each, every turning point for the next target, and from each new arc every turning point
        for the one after; the least total inserted length wins.

        Arcs after the first have a forward angle in (0, pi); the first is the minor arc, its
        heading at the port pointing to increasing z. Every chain is enumerated, then validated
        cheapest first, so only the chains that could be the answer pay for collision checks.
        Ties keep the first found (rotation index, then turning point in increasing s, then
        order, then port index), so results are deterministic and independent of the thread
        count. */
    class MultiTargetSearch
    {
    public:
        /** \brief A search for \e targets with a needle of radius \e radius; \e validator may
            be null (every arc allowed) and must outlive the search. */
        MultiTargetSearch(double radius, std::vector<Eigen::Vector3d> targets, const ArcValidator *validator,
                          SearchSettings settings);

        /** \brief The least-damage chain from \e port for one \e order (indices from 0). */
        std::optional<InsertionChain> bestChain(const Eigen::Vector3d &port, const std::vector<int> &order) const;

        /** \brief The least-damage chain from \e port for one \e order, and the best of the
            paper's pattern, from one enumeration. */
        BestChains bestChains(const Eigen::Vector3d &port, const std::vector<int> &order) const;

        /** \brief The least-damage chain from \e port for one \e order whose first arc has
            exactly the rotation \e rotation (radians): the continuous refinement's objective. */
        std::optional<InsertionChain> bestChainAt(const Eigen::Vector3d &port, const std::vector<int> &order,
                                                  double rotation) const;

        /** \brief Damage maps over \e grid and the optimum, in parallel over ports. */
        SearchResult run(const PortGrid &grid) const;

        /** \brief Every target order, in lexicographic order. */
        const std::vector<std::vector<int>> &orders() const
        {
            return orders_;
        }

    private:
        struct CandidateTree;
        BestChains bestChainsOver(const Eigen::Vector3d &port, const std::vector<int> &order,
                                  const std::vector<double> &rotations) const;
        /** True if every arc of the chain starts on the arc before it. */
        static bool isPatternChain(const CandidateTree &tree, int leaf);
        /** Adds every chain continuing from \e node (the arc reaching order[depth]) to \e tree. */
        void grow(CandidateTree &tree, int node, const std::vector<int> &order, std::size_t depth) const;
        /** The spin steps the plan of one complete chain makes, spins back included. */
        unsigned spinsOf(const CandidateTree &tree, int leaf) const;
        /** Checks the arcs of one complete chain, each at most once per tree. */
        bool isChainValid(CandidateTree &tree, int leaf) const;
        InsertionChain chainOf(const CandidateTree &tree, int leaf, const Eigen::Vector3d &port,
                               const std::vector<int> &order) const;

        double radius_;
        std::vector<Eigen::Vector3d> targets_;
        const ArcValidator *validator_;
        SearchSettings settings_;
        std::vector<std::vector<int>> orders_;
    };
}  // namespace needleplan

#endif
