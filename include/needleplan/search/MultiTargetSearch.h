#ifndef NEEDLEPLAN_SEARCH_MULTI_TARGET_SEARCH_H
#define NEEDLEPLAN_SEARCH_MULTI_TARGET_SEARCH_H

#include "needleplan/plan/InsertionChain.h"
#include "needleplan/search/ArcValidator.h"
#include "needleplan/search/DamageMaps.h"
#include "needleplan/search/SearchSettings.h"
#include "needleplan/search/StopRequest.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace needleplan
{
    namespace detail
    {
        struct CandidateTree;
        class ChainGrowth;
    }  // namespace detail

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

        /** \brief The least-damage chain from \e port over every order, and the best of the
            paper's pattern, by SearchSettings::orderSearch: every order in turn, branch and
            bound (exact), or the beam search (heuristic, without the local improvement). Returns
            early, with the best found so far and \e finished (if given) set false, once \e stop
            says so. */
        BestChains bestChainsOverOrders(const Eigen::Vector3d &port, const StopRequest &stop = {},
                                        bool *finished = nullptr) const;

        /** \brief Local improvement of \e chain at its port: the best chain for its order, then
            for orders one move or swap of a target away, while one is better (each order's
            search is cut short after a fixed node budget). Within the paper's pattern if
            \e withinPattern. Never worse than \e chain; stops with the best so far once \e stop
            says so. */
        InsertionChain improveOrder(const InsertionChain &chain, bool withinPattern = false,
                                    const StopRequest &stop = {}) const;

        /** \brief Damage maps over \e grid and the optimum, in parallel over ports. With the beam
            search the best port's chain is then improved (improveOrder). Without the
            exhaustive search, DamageMaps::orders holds only the orders best at some port, and
            each port's damage is in its best order's map only. */
        SearchResult run(const PortGrid &grid) const;

        /** \brief The most targets a search takes. */
        static constexpr std::size_t kMaxTargets = limit::kMaxTargets;

        /** \brief The settings the search runs with. */
        const SearchSettings &settings() const
        {
            return settings_;
        }

        /** \brief The needle's radius of curvature. */
        double radius() const
        {
            return radius_;
        }

        /** \brief The validity checker the search consults (null: none). */
        const ArcValidator *validator() const
        {
            return validator_;
        }

        /** \brief The targets, indexed as in the orders. */
        const std::vector<Eigen::Vector3d> &targets() const
        {
            return targets_;
        }

        /** \brief Every target order, in lexicographic order (exhaustive search only; empty otherwise). */
        const std::vector<std::vector<int>> &orders() const
        {
            return orders_;
        }

    private:
        BestChains bestChainsOver(const Eigen::Vector3d &port, const std::vector<int> &order,
                                  const std::vector<double> &rotations) const;
        /** bestChainsOver() by SearchSettings::fastEnumeration: the same answer, bit for bit. */
        BestChains bestChainsFast(const Eigen::Vector3d &port, const std::vector<int> &order,
                                    const std::vector<double> &rotations) const;
        /** The best chains of \e order among those \e growth offers, ignoring every chain a
            bound proves to cost more than \e ceiling (an upper bound on the best's damage). */
        BestChains bestChainsBelow(const detail::ChainGrowth &growth, const Eigen::Vector3d &port,
                                   const std::vector<int> &order, const std::vector<double> &rotations,
                                   double ceiling) const;
        std::optional<InsertionChain> beamChain(const Eigen::Vector3d &port, const SearchSettings &settings,
                                                const StopRequest &stop = {}) const;
        DamageMaps damageMaps(const PortGrid &grid, const std::vector<std::vector<double>> &perOrder,
                              const std::vector<std::optional<InsertionChain>> &chains) const;

        double radius_;
        std::vector<Eigen::Vector3d> targets_;
        const ArcValidator *validator_;
        SearchSettings settings_;
        std::vector<std::vector<int>> orders_;
        std::vector<double> rotations_;
        std::vector<double> rotationCos_, rotationSin_;  // of rotations_
    };
}  // namespace needleplan

#endif
