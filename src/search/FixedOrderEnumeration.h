#ifndef NEEDLEPLAN_SRC_SEARCH_FIXED_ORDER_ENUMERATION_H
#define NEEDLEPLAN_SRC_SEARCH_FIXED_ORDER_ENUMERATION_H

// Internal to the search: the streamlined enumeration of one order's chains. Not installed.

#include "CandidateTree.h"

#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/search/MultiTargetSearch.h"

#include <array>
#include <cstddef>
#include <vector>

namespace needleplan::detail
{
    struct FixedOrderScratch;
    class RotationQueue;

    /** The best chains of one order of two targets or more by the streamlined kernels
        (ChainGrowth::hasFastEnumeration()): the answer of enumerating every chain and taking
        the first valid one of least damage, ties to the one enumerated first, bit for bit.

        The chains up to the last target are built as the full enumeration builds them, the last
        arcs only costed, and those are ranked by (cost, rotation, parent's place, place among
        the parent's arcs): the enumeration's order. The rotations are enumerated in order of a
        floor on their chains' costs (ChainCostBound), and only until the first valid chain in
        rank order costs less than every floor left: none left can then rank before it. */
    class FixedOrderEnumeration
    {
    public:
        /** The chains from \e port in \e order with the first arc at each of \e rotations;
            \e cosines and \e sines, if given, are theirs, computed once by the caller. */
        FixedOrderEnumeration(const ChainGrowth &growth, const Eigen::Vector3d &port, const std::vector<int> &order,
                              const std::vector<double> &rotations, const std::vector<double> *cosines = nullptr,
                              const std::vector<double> *sines = nullptr);

        /** The best chain and the best of the paper's pattern (where asked for). */
        BestChains solve();

    private:
        double cosOf(std::size_t k) const;
        double sinOf(std::size_t k) const;
        /** Fills the floors of every rotation (0 where they are not worth computing); true if
            they were computed. */
        bool floorAll();
        /** Builds rotation \e k's chains and ranks their last arcs. */
        void evaluate(std::size_t k);
        /** Grows the chain ending at \e node (reaching order[depth]) down to the last arcs. */
        void descend(int node, std::size_t depth);
        /** Ranks the last arcs enumerated so far and takes, in rank order, the first valid one
            for each answer still open while it costs less than every floor left. Returns the
            cost of the arc it stopped at undecided, or +infinity. */
        double takeDecided(RotationQueue &any, RotationQueue &pattern);
        /** Enumerates every rotation of \e queue that may rank before \e undecided, or (none
            was) the next \e batch by floor. */
        void enumerateMore(RotationQueue &queue, double undecided, std::size_t batch);

        const ChainGrowth &growth_;
        const Eigen::Vector3d &port_;
        const std::vector<int> &order_;
        const std::vector<double> &rotations_;
        const std::vector<double> *cosines_;
        const std::vector<double> *sines_;
        FirstArcFamily family_;
        double endCos_, endSin_;  // of the first arcs' angle
        FixedOrderScratch &scratch_;
        BestChains found_;
        std::size_t sorted_{0};  // the ranked arcs sorted so far
        // The root being grown, its turning points for the second target, the rotation's
        // index and the count of its chains up to the last target but one.
        CandidateTree::Node root_;
        CandidateTree::Ends rootEnds_;
        std::array<double, 2> rootParams_{};
        std::size_t rootCount_{0};
        int rotation_{0};
        int parents_{0};
    };
}  // namespace needleplan::detail

#endif
