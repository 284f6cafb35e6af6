#ifndef NEEDLEPLAN_SRC_SEARCH_TURN_CACHE_H
#define NEEDLEPLAN_SRC_SEARCH_TURN_CACHE_H

// Internal to the search: the turning points a depth-first search finds again on the arcs its
// chains retract along. Not installed.

#include "needleplan/Limits.h"
#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/TurningPoint.h"

#include "../geometry/TurningPointCandidates.h"

#include <array>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace needleplan::detail
{
    /** What ChainGrowth::addChildrenFast() finds on one arc towards one target, for the chains
        grown later that retract to the same arc, cut shorter: the closed form's roots on its
        circle, and the turning points at the candidates met so far. A cut moves a candidate only
        where it falls within round-off of the cut, so at most two are kept, each by its s. */
    struct ArcTurns
    {
        struct Turn
        {
            double s{0.0};
            bool found{false};  // fastTurningPointAt() gave a turning point there
            TurningPoint tp;
            double endCos{0.0}, endSin{0.0}, cosS{0.0}, sinS{0.0};
            /** The targets' distances to the channel of the arc that leaves here (the arc, this
                arc up to s, and the arcs this one grew from up to their branch points): the
                same for every chain that takes this turn, for the bound of its damage to come. */
            std::array<double, limit::kMaxTargets> toChannel;
            unsigned distancesKnown{0};  // the targets whose toChannel is set
        };
        /** Bounded curvature: the CS paths from this arc (and its straight piece) cut at \e upTo
            to the target, at boundedTurningPoints()' parameters, that pass every test no chain
            changes (in the order found); the chains retracting to the same cut take them again. */
        struct BoundedCut
        {
            double upTo{0.0};
            std::vector<std::pair<double, CsPath>> paths;  // (u, the path from there)
        };
        CircleRoots roots;
        std::array<Turn, 2> turns;
        std::size_t known{0};
        /** The cuts kept, the latest at cutsNext - 1 (a ring: a depth-first search meets its
            chains' cuts of one arc a few at a time). */
        std::array<BoundedCut, 4> cuts;
        std::size_t cutsKept{0}, cutsNext{0};

        /** The turn kept at \e s (the same bits), or null. */
        Turn *at(double s);
        /** Room for the turn at \e s, or null if two others are kept. */
        Turn *room(double s);
        /** The paths kept for the cut at \e upTo (the same bits), or null. */
        const BoundedCut *cutAt(double upTo) const;
        /** Room for the paths of the cut at \e upTo (emptied), in place of the oldest if four are kept. */
        BoundedCut &newCut(double upTo);
    };

    /** ArcTurns by arc (a node of a search's tree) and target, for a depth-first search: what
        the search finds while it grows a chain's branch is dropped when the branch is done
        (release()), before the tree's nodes of that branch are, so that an entry always belongs
        to the node now at its index. */
    class TurnCache
    {
    public:
        /** An empty cache for a search over \e targets targets. */
        explicit TurnCache(std::size_t targets = 0);

        /** Empties the cache, for a new tree of \e targets targets. */
        void reset(std::size_t targets);
        /** The entry of \e node's arc towards \e target, or null. */
        ArcTurns *find(int node, int target);
        /** A new entry of \e node's arc towards \e target with \e roots and no turns yet. An
            entry stays where it is until its node's branch is released. */
        ArcTurns &add(int node, int target, const CircleRoots &roots);
        /** A new entry of \e node's insertion towards \e target with no bounded cuts yet (its
            roots and turns are not used). */
        ArcTurns &addBounded(int node, int target);
        /** How much the cache holds: release() drops what was added after. */
        std::size_t mark() const
        {
            return used_;
        }
        /** Drops the entries of the nodes that entered the cache after \e mark. */
        void release(std::size_t mark);

    private:
        /** The entry of \e node towards \e target, in a slot of its node's (taken if needed). */
        ArcTurns &entry(int node, int target);

        std::size_t targets_{0};
        std::size_t used_{0};               // slots in use, one per node, in the order taken
        std::vector<int> slotOf_;      // by node: its slot, or -1
        std::vector<int> nodeOf_;      // by slot
        std::vector<unsigned> known_;  // by slot: the targets it holds entries for
        std::vector<std::unique_ptr<ArcTurns[]>> entries_;  // by slot, then target: never moved
    };
}  // namespace needleplan::detail

#endif
