#ifndef NEEDLEPLAN_SRC_SEARCH_CHAIN_STATES_H
#define NEEDLEPLAN_SRC_SEARCH_CHAIN_STATES_H

// Internal to the search: the states of chains branch and bound has met, so that a chain that
// reaches a state dearer than one met before is not grown again. Not installed.

#include "CandidateTree.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace needleplan::detail
{
    /** What the rest of a search can add to a chain depends on the targets it has reached, on
        its channel (the arcs the needle can retract to, each cut where it was left; and, under a
        spin limit, the spins it has used) and on its damage, through rules that only get
        stricter as the damage grows (the limit on the total length, the cuts of paths through
        waypoints against the best so far). Two chains in the same state therefore have the same
        completions, arc for arc, but for some the dearer one loses: a rule that is not monotone
        in the damage would break this. A state is known by a 128-bit hash of the exact bits of
        those numbers: taken for a random one, q lookups among m states mistake one state for
        another with a chance of about q m / 2^128 (below 1e-20 for the 2^20 states a search
        keeps and 10^12 lookups). */
    struct ChainState
    {
        std::uint64_t low{0}, high{0};
    };

    /** The states of the chains of one search's tree: each insertion's part (its arc, its
        straight piece, and what it starts on, cut where it leaves) is hashed once and kept by
        node, so that a chain's state costs a few words more. */
    class ChainStates
    {
    public:
        /** For a tree of arcs (every arc back to the port is the channel) or the paper's
            pattern (the last insertion alone), with the spins a chain used where \e countSpins. */
        ChainStates(bool treeOfArcs, bool countSpins) : treeOfArcs_(treeOfArcs), countSpins_(countSpins)
        {
        }
        /** The state of the chain ending at \e node of \e tree. */
        ChainState stateOf(const CandidateTree &tree, int node);
        /** Forgets the parts of nodes from \e size on (the tree dropped them). */
        void truncate(std::size_t size)
        {
            if (parts_.size() > size)
                parts_.resize(size);
        }

    private:
        /** Node \e node's insertion with everything it starts on, cut where it leaves it. */
        ChainState partOf(const CandidateTree &tree, int node);

        bool treeOfArcs_, countSpins_;
        std::vector<ChainState> parts_;  // by node; (0, 0) where not hashed yet
    };

    /** The least damage of a valid chain met in each state, and of a valid chain of the paper's
        pattern: buckets of two states (a cache line each), as many as the states met, up to
        kMaxBuckets (32 MiB per search); beyond that a new state takes the place of the dearer
        state of its bucket, so that memory stays bounded (a state forgotten only drops less). */
    class ChainStateTable
    {
    public:
        /** The least damages recorded in a state (+infinity where none). */
        struct Least
        {
            double any, pattern;
        };
        static constexpr std::size_t kMaxBuckets = std::size_t(1) << 19;

        /** Forgets every state. */
        void clear();
        /** The least damages recorded in \e state. */
        Least find(const ChainState &state) const;
        /** Records a valid chain of damage \e cost in \e state (\e pattern if it is one of the
            paper's pattern). */
        void record(const ChainState &state, double cost, bool pattern);
        /** The states kept. */
        std::size_t size() const
        {
            return used_;
        }

    private:
        struct Slot
        {
            std::uint64_t low{0}, high{0};
            double any{0.0}, pattern{0.0};
            bool used() const
            {
                return low != 0 || high != 0;
            }
        };
        struct alignas(64) Bucket
        {
            Slot slots[2];
        };
        /** The slot of \e state in its bucket, else a free one, else the dearer one. */
        std::size_t slotFor(const ChainState &state) const;
        void grow();

        std::vector<Bucket> buckets_;
        std::size_t used_{0};
    };
}  // namespace needleplan::detail

#endif
