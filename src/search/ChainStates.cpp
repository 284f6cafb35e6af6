#include "ChainStates.h"

#include <cstring>
#include <limits>

namespace needleplan::detail
{
    namespace
    {
        /** Two 64-bit lanes that mix each word in differently, each ended by a different
            finaliser (those of SplitMix64 and of MurmurHash3): together a 128-bit hash. */
        class StateHash
        {
        public:
            void add(std::uint64_t word)
            {
                // One multiplication per lane and word; the finalisers in state() spread the bits.
                low_ = (low_ ^ word) * 0x9e3779b97f4a7c15ULL;
                low_ ^= low_ >> 29;
                high_ = (high_ + word) * 0xc2b2ae3d27d4eb4fULL;
                high_ = (high_ << 31) | (high_ >> 33);
            }
            void add(double value)
            {
                std::uint64_t bits = 0;
                std::memcpy(&bits, &value, sizeof bits);
                add(bits);
            }
            void add(const ChainState &part)
            {
                add(part.low);
                add(part.high);
            }
            void add(const Eigen::Vector3d &v)
            {
                add(v.x());
                add(v.y());
                add(v.z());
            }
            ChainState state() const
            {
                // (0, 0) marks an empty slot of the table.
                const std::uint64_t low = splitMix(low_), high = murmurMix(high_);
                return {low, low == 0 && high == 0 ? 1 : high};
            }

        private:
            static std::uint64_t splitMix(std::uint64_t z)
            {
                z += 0x9e3779b97f4a7c15ULL;
                z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
                z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
                return z ^ (z >> 31);
            }
            static std::uint64_t murmurMix(std::uint64_t k)
            {
                k ^= k >> 33;
                k *= 0xff51afd7ed558ccdULL;
                k ^= k >> 33;
                k *= 0xc4ceb9fe1a85ec53ULL;
                return k ^ (k >> 33);
            }
            std::uint64_t low_{0x243f6a8885a308d3ULL}, high_{0x13198a2e03707344ULL};
        };

        constexpr std::size_t kFirstBuckets = 512;
    }  // namespace

    ChainState ChainStates::partOf(const CandidateTree &tree, int node)
    {
        if (parts_.size() <= std::size_t(node))
            parts_.resize(tree.nodes.size());
        if (parts_[std::size_t(node)].low != 0 || parts_[std::size_t(node)].high != 0)
            return parts_[std::size_t(node)];
        const CandidateTree::Node &insertion = tree[node];
        StateHash hash;
        hash.add(insertion.arc.center);
        hash.add(insertion.arc.e1);
        hash.add(insertion.arc.e2);
        hash.add(insertion.arc.radius);
        hash.add(insertion.arc.angle);
        hash.add(insertion.straight);
        // What the needle can retract to below it: the insertion it starts on, cut here.
        if (treeOfArcs_ && insertion.branchFrom >= 0)
        {
            hash.add(partOf(tree, insertion.branchFrom));
            hash.add(insertion.turnParam);
        }
        return parts_[std::size_t(node)] = hash.state();
    }

    ChainState ChainStates::stateOf(const CandidateTree &tree, int node)
    {
        StateHash hash;
        hash.add(std::uint64_t(tree.reachedMask(node)));
        if (countSpins_)
            hash.add(std::uint64_t(tree[node].spins));
        hash.add(partOf(tree, node));  // the last insertion whole, with all it starts on
        return hash.state();
    }

    void ChainStateTable::clear()
    {
        std::vector<Bucket>().swap(buckets_);  // its memory too
        used_ = 0;
    }

    std::size_t ChainStateTable::slotFor(const ChainState &state) const
    {
        const std::size_t bucket = std::size_t(state.low) & (buckets_.size() - 1);
        const Slot *slots = buckets_[bucket].slots;
        for (std::size_t k = 0; k < 2; ++k)
            if (!slots[k].used() || (slots[k].low == state.low && slots[k].high == state.high))
                return 2 * bucket + k;
        // Full: the dearer state gives way, as it stands for fewer chains.
        return 2 * bucket + (slots[0].any >= slots[1].any ? 0 : 1);
    }

    ChainStateTable::Least ChainStateTable::find(const ChainState &state) const
    {
        constexpr double kNone = std::numeric_limits<double>::infinity();
        if (buckets_.empty())
            return {kNone, kNone};
        const std::size_t at = slotFor(state);
        const Slot &slot = buckets_[at / 2].slots[at % 2];
        if (slot.low == state.low && slot.high == state.high)
            return {slot.any, slot.pattern};
        return {kNone, kNone};
    }

    void ChainStateTable::record(const ChainState &state, double cost, bool pattern)
    {
        constexpr double kNone = std::numeric_limits<double>::infinity();
        if (buckets_.empty())
            buckets_.resize(kFirstBuckets);
        std::size_t at = slotFor(state);
        Slot *slot = &buckets_[at / 2].slots[at % 2];
        if (slot->low != state.low || slot->high != state.high)
        {
            // A new state. The table is kept at most half full while it may grow, so that few
            // states give way.
            if (used_ + 1 > buckets_.size() && buckets_.size() < kMaxBuckets)
            {
                grow();
                at = slotFor(state);
                slot = &buckets_[at / 2].slots[at % 2];
            }
            if (!slot->used())
                ++used_;
            *slot = Slot{state.low, state.high, kNone, kNone};
        }
        slot->any = std::min(slot->any, cost);
        if (pattern)
            slot->pattern = std::min(slot->pattern, cost);
    }

    void ChainStateTable::grow()
    {
        std::vector<Bucket> old(buckets_.size() * 2);
        old.swap(buckets_);
        used_ = 0;
        for (const Bucket &bucket : old)
            for (const Slot &slot : bucket.slots)
                if (slot.used())
                {
                    const std::size_t at = slotFor({slot.low, slot.high});
                    Slot &to = buckets_[at / 2].slots[at % 2];
                    used_ += to.used() ? 0 : 1;
                    to = slot;
                }
    }
}  // namespace needleplan::detail
