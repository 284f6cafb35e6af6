#include "TurnCache.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace needleplan::detail
{
    namespace
    {
        /** Two parameters are the same if their bits are: -0 is not 0 for the turns kept. */
        bool sameBits(double a, double b)
        {
            std::uint64_t x = 0, y = 0;
            std::memcpy(&x, &a, sizeof x);
            std::memcpy(&y, &b, sizeof y);
            return x == y;
        }
    }  // namespace

    ArcTurns::Turn *ArcTurns::at(double s)
    {
        for (std::size_t k = 0; k < known; ++k)
            if (sameBits(turns[k].s, s))
                return &turns[k];
        return nullptr;
    }

    ArcTurns::Turn *ArcTurns::room(double s)
    {
        if (known == turns.size())
            return nullptr;
        Turn &turn = turns[known++];
        turn.s = s;
        turn.distancesKnown = 0;
        return &turn;
    }

    const ArcTurns::BoundedCut *ArcTurns::cutAt(double upTo) const
    {
        for (std::size_t k = 0; k < cutsKept; ++k)
            if (sameBits(cuts[k].upTo, upTo))
                return &cuts[k];
        return nullptr;
    }

    ArcTurns::BoundedCut &ArcTurns::newCut(double upTo)
    {
        const std::size_t k = cutsNext;
        cutsNext = (k + 1) % cuts.size();
        cutsKept = std::max(cutsKept, k + 1);
        BoundedCut &cut = cuts[k];
        cut.upTo = upTo;
        cut.paths.clear();  // keeps its room: the search does not allocate once warm
        return cut;
    }

    TurnCache::TurnCache(std::size_t targets)
    {
        reset(targets);
    }

    void TurnCache::reset(std::size_t targets)
    {
        targets_ = targets;
        used_ = 0;
        slotOf_.clear();
        nodeOf_.clear();
        known_.clear();
        entries_.clear();
    }

    ArcTurns *TurnCache::find(int node, int target)
    {
        if (std::size_t(node) >= slotOf_.size() || slotOf_[std::size_t(node)] < 0)
            return nullptr;
        const std::size_t slot = std::size_t(slotOf_[std::size_t(node)]);
        if ((known_[slot] & (1u << unsigned(target))) == 0)
            return nullptr;
        return &entries_[slot][std::size_t(target)];
    }

    ArcTurns &TurnCache::entry(int node, int target)
    {
        if (std::size_t(node) >= slotOf_.size())
            slotOf_.resize(std::size_t(node) + 1, -1);
        int &slot = slotOf_[std::size_t(node)];
        if (slot < 0)
        {
            slot = int(used_++);
            if (nodeOf_.size() < used_)
            {
                nodeOf_.resize(used_);
                known_.resize(used_);
                entries_.push_back(std::make_unique<ArcTurns[]>(targets_));
            }
            nodeOf_[std::size_t(slot)] = node;
            known_[std::size_t(slot)] = 0;
        }
        known_[std::size_t(slot)] |= 1u << unsigned(target);
        return entries_[std::size_t(slot)][std::size_t(target)];
    }

    ArcTurns &TurnCache::add(int node, int target, const CircleRoots &roots)
    {
        // Only what a new entry is read by is set: a whole new ArcTurns is ten times as much to write.
        ArcTurns &added = entry(node, target);
        added.roots = roots;
        added.known = 0;
        return added;
    }

    ArcTurns &TurnCache::addBounded(int node, int target)
    {
        ArcTurns &added = entry(node, target);
        added.cutsKept = added.cutsNext = 0;
        return added;
    }

    void TurnCache::release(std::size_t mark)
    {
        while (used_ > mark)
            slotOf_[std::size_t(nodeOf_[--used_])] = -1;
    }
}  // namespace needleplan::detail
