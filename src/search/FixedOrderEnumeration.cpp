#include "FixedOrderEnumeration.h"

#include "ChainCostBound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace needleplan::detail
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** A rotation's floor is sharp up to this (relative) above the least floor so far. */
        constexpr double kFloorCutoffSlack = 1e-5;

        using Floors = std::vector<ChainCostFloor>;
        using Floor = double ChainCostFloor::*;

        /** A chain's last arc in the ranking. */
        struct RankedArc
        {
            ChainGrowth::LastArc arc;
            int rotation;       // index into the rotations
            int parent;         // place of the parent (the chain up to the last target but one) in it
            int place;          // among that parent's last arcs
            signed char valid;  // -1 not checked yet
        };

        /** The enumeration's rank: by cost, then by place in the enumeration. */
        bool ranksBefore(const RankedArc &a, const RankedArc &b)
        {
            if (a.arc.cost != b.arc.cost)
                return a.arc.cost < b.arc.cost;
            if (a.rotation != b.rotation)
                return a.rotation < b.rotation;
            return a.parent < b.parent || (a.parent == b.parent && a.place < b.place);
        }
    }  // namespace

    /** The rotations not enumerated yet, by one of their floors (then index): the least two
        are noted as the floors come, and the rest sorted only if a third is asked for. */
    class RotationQueue
    {
    public:
        RotationQueue(const Floors &floors, Floor floor, const std::vector<char> &evaluated)
          : floors_(floors), floor_(floor), evaluated_(evaluated)
        {
        }
        /** Notes rotation \e k's floor; in increasing k. */
        void note(std::size_t k)
        {
            const double value = floors_[k].*floor_;
            if (!(value < kInfinity))
                return;
            if (leastTwo_[0] < 0 || value < valueOf(leastTwo_[0]))
            {
                leastTwo_[1] = leastTwo_[0];
                leastTwo_[0] = int(k);
            }
            else if (leastTwo_[1] < 0 || value < valueOf(leastTwo_[1]))
                leastTwo_[1] = int(k);
        }
        /** The least floor of the rotations left (+infinity if none has a chain). */
        double least()
        {
            const int k = front();
            return k < 0 ? kInfinity : valueOf(k);
        }
        /** The rotation of least floor left, or -1. */
        int front()
        {
            if (!sortedAll_)
            {
                for (int k : leastTwo_)
                    if (k < 0 || !evaluated_[std::size_t(k)])
                        return k;
                sortRest();
            }
            while (next_ < sorted_.size() && evaluated_[std::size_t(sorted_[next_])])
                ++next_;
            return next_ < sorted_.size() ? sorted_[next_] : -1;
        }

    private:
        double valueOf(int k) const
        {
            return floors_[std::size_t(k)].*floor_;
        }
        void sortRest()
        {
            sortedAll_ = true;
            for (std::size_t k = 0; k < floors_.size(); ++k)
                if (!evaluated_[k] && floors_[k].*floor_ < kInfinity)
                    sorted_.push_back(int(k));
            std::stable_sort(sorted_.begin(), sorted_.end(), [this](int a, int b) { return valueOf(a) < valueOf(b); });
        }

        const Floors &floors_;
        Floor floor_;
        const std::vector<char> &evaluated_;
        std::array<int, 2> leastTwo_{-1, -1};
        bool sortedAll_{false};
        std::vector<int> sorted_;
        std::size_t next_{0};
    };

    /** Reused across calls on a thread: no allocation once the first ports have sized them. */
    struct FixedOrderScratch
    {
        CandidateTree tree;
        std::vector<int> stack;
        std::vector<ChainGrowth::LastArc> arcs;
        std::vector<RankedArc> ranked;
        Floors floors;
        std::vector<char> evaluated;
    };

    namespace
    {
        FixedOrderScratch &threadScratch()
        {
            thread_local FixedOrderScratch scratch;
            return scratch;
        }
    }  // namespace

    FixedOrderEnumeration::FixedOrderEnumeration(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                                 const std::vector<int> &order, const std::vector<double> &rotations,
                                                 const std::vector<double> *cosines, const std::vector<double> *sines)
      : growth_(growth), port_(port), order_(order), rotations_(rotations), cosines_(cosines), sines_(sines)
        // As addRoots(): alpha = 0 towards the second target.
        ,
        family_(port, growth.targets()[std::size_t(order[0])], growth.radius(),
                growth.targets()[std::size_t(order[1])]),
        endCos_(std::cos(family_.arcAngle())), endSin_(std::sin(family_.arcAngle())), scratch_(threadScratch())
    {
    }

    double FixedOrderEnumeration::cosOf(std::size_t k) const
    {
        return cosines_ != nullptr ? (*cosines_)[k] : std::cos(rotations_[k]);
    }

    double FixedOrderEnumeration::sinOf(std::size_t k) const
    {
        return sines_ != nullptr ? (*sines_)[k] : std::sin(rotations_[k]);
    }

    BestChains FixedOrderEnumeration::solve()
    {
        scratch_.tree.truncate(0);
        scratch_.stack.clear();
        scratch_.ranked.clear();
        if (!family_.exists())
            return {};
        const bool floored = floorAll();
        const std::size_t count = rotations_.size();
        scratch_.evaluated.assign(count, 0);
        const bool alsoPattern = growth_.settings().alsoPattern;
        RotationQueue anyQueue(scratch_.floors, &ChainCostFloor::any, scratch_.evaluated);
        RotationQueue patternQueue(scratch_.floors, &ChainCostFloor::pattern, scratch_.evaluated);
        for (std::size_t k = 0; k < count; ++k)
        {
            anyQueue.note(k);
            if (alsoPattern)
                patternQueue.note(k);
        }
        if (!floored)
            for (std::size_t k = 0; k < count; ++k)
                evaluate(k);  // all at once, in turn
        for (std::size_t batch = 1;;)
        {
            const double undecided = takeDecided(anyQueue, patternQueue);
            // Done once each answer is found or nothing left can give it one.
            const bool bestDone = found_.best || anyQueue.least() == kInfinity;
            const bool patternDone = !alsoPattern || found_.pattern || patternQueue.least() == kInfinity;
            if (bestDone && patternDone)
                break;
            enumerateMore(found_.best ? patternQueue : anyQueue, undecided, batch);
            if (undecided == kInfinity)
                batch *= 2;
        }
        return found_;
    }

    bool FixedOrderEnumeration::floorAll()
    {
        // On long orders, or with a single rotation (the refinement's), the floors would cost
        // more than they save: every rotation then has floor 0 and is enumerated.
        Floors &floors = scratch_.floors;
        const std::size_t count = rotations_.size();
        floors.resize(count);
        if (!(growth_.settings().rotationFloors && order_.size() <= ChainCostBound::kFlooredTargets && count > 1))
        {
            floors.assign(count, {0.0, 0.0});
            return false;
        }
        // Each floor is sharp only below the least so far, and a little above it so that the
        // chain that wins is sure to lie below; +infinity where no first arc is allowed.
        const ChainCostBound bound(growth_.radius(), growth_.targets(), growth_.settings().treeOfArcs);
        ChainCostFloor cutoff{kInfinity, kInfinity};
        for (std::size_t k = 0; k < count; ++k)
        {
            floors[k] = {kInfinity, kInfinity};
            const Arc arc = family_.arcAt(cosOf(k), sinOf(k));
            if (!growth_.isAllowedFirstArc(arc))
                continue;
            floors[k] = bound.floorFrom(arc, endCos_, endSin_, order_, cutoff);
            if (!(floors[k].any >= 0.0 && floors[k].pattern >= 0.0))
                floors[k] = {0.0, 0.0};  // not bounded: enumerated first
            cutoff.any = std::min(cutoff.any, floors[k].any * (1.0 + kFloorCutoffSlack));
            cutoff.pattern = std::min(cutoff.pattern, floors[k].pattern * (1.0 + kFloorCutoffSlack));
        }
        return true;
    }

    void FixedOrderEnumeration::evaluate(std::size_t k)
    {
        scratch_.evaluated[k] = 1;
        if (!growth_.familyRoot(family_, order_[0], rotations_[k], cosOf(k), sinOf(k), endCos_, endSin_, order_[1],
                                root_, rootEnds_, rootParams_, rootCount_) ||
            rootCount_ == 0)
            return;  // with no turning point for the second target no chain goes on
        CandidateTree &tree = scratch_.tree;
        const std::size_t mark = tree.nodes.size(), before = scratch_.ranked.size();
        parents_ = 0;
        rotation_ = int(k);
        descend(tree.add(root_, rootEnds_), 0);
        if (scratch_.ranked.size() == before)
            tree.truncate(mark);  // no chain reaches the last target: nothing refers to these
    }

    void FixedOrderEnumeration::descend(int node, std::size_t depth)
    {
        CandidateTree &tree = scratch_.tree;
        if (depth + 2 == order_.size())
        {
            std::vector<ChainGrowth::LastArc> &arcs = scratch_.arcs;
            arcs.clear();
            growth_.lastArcs(tree, node, order_.back(), arcs);
            for (std::size_t a = 0; a < arcs.size(); ++a)
                scratch_.ranked.push_back({arcs[a], rotation_, parents_, int(a), -1});
            ++parents_;
            return;
        }
        std::vector<int> &stack = scratch_.stack;
        const std::size_t from = stack.size();
        // A root comes with its turning points for the second target.
        if (depth == 0)
            growth_.addChildrenFast(tree, node, order_[1], stack, &rootParams_, rootCount_);
        else
            growth_.addChildrenFast(tree, node, order_[depth + 1], stack);
        const std::size_t to = stack.size();
        for (std::size_t i = from; i < to; ++i)
            descend(stack[i], depth + 1);
        stack.resize(from);
    }

    double FixedOrderEnumeration::takeDecided(RotationQueue &any, RotationQueue &pattern)
    {
        std::vector<RankedArc> &ranked = scratch_.ranked;
        std::sort(ranked.begin() + std::ptrdiff_t(sorted_), ranked.end(), ranksBefore);
        std::inplace_merge(ranked.begin(), ranked.begin() + std::ptrdiff_t(sorted_), ranked.end(), ranksBefore);
        sorted_ = ranked.size();
        const SearchSettings &settings = growth_.settings();
        const double anyLeft = any.least();
        const double patternLeft = settings.alsoPattern ? pattern.least() : kInfinity;
        // The first valid chain in rank order wins, once nothing left to enumerate may rank
        // before it.
        for (RankedArc &leaf : ranked)
        {
            const bool forBest = !found_.best;
            const bool forPattern = settings.alsoPattern && !found_.pattern && leaf.arc.pattern;
            if (!forBest && !(settings.alsoPattern && !found_.pattern))
                break;
            if ((!forBest && !forPattern) || (settings.limits.maxSpins && leaf.arc.spins > *settings.limits.maxSpins))
                continue;
            if (!(leaf.arc.cost < (forBest ? anyLeft : patternLeft)))
                return leaf.arc.cost;
            if (leaf.valid < 0)
            {
                const int node = growth_.addLastArc(scratch_.tree, leaf.arc, order_.back());
                leaf.valid = growth_.isChainValid(scratch_.tree, node) ? 1 : 0;
                if (leaf.valid)
                    growth_.completeSpins(scratch_.tree, node);
            }
            if (!leaf.valid)
                continue;
            if (forBest)
                found_.best = scratch_.tree.chainOf(leaf.arc.added, port_);
            if (forPattern)
                found_.pattern = scratch_.tree.chainOf(leaf.arc.added, port_);
        }
        return kInfinity;
    }

    void FixedOrderEnumeration::enumerateMore(RotationQueue &queue, double undecided, std::size_t batch)
    {
        for (std::size_t taken = 0;; ++taken)
        {
            const double least = queue.least();
            const bool enough = undecided < kInfinity ? !(least <= undecided) : taken == batch;
            if (least == kInfinity || (taken > 0 && enough))
                break;
            evaluate(std::size_t(queue.front()));
        }
    }
}  // namespace needleplan::detail
