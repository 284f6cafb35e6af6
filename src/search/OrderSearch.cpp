#include "OrderSearch.h"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

namespace needleplan::detail
{
    namespace
    {
        /** A bound can only be trusted to round-off: shave it so that a branch whose best
            completion ties the incumbent in exact arithmetic is never cut by a rounding error. */
        constexpr double kBoundSlack = limit::kBoundSlack;

        /** Branch and bound checks this many first insertions of a chain before it grows them:
            theirs are the largest branches, which an arc through an obstacle would have it grow
            in vain (the rest are checked as leaves, where few are offered). Measured on one
            thread: 5 x 5 ports, 8 targets, the vessel mesh 5.1 s against 3.2 s, four spheres
            3.9 s against 3.2 s; checking 1 or 3 insertions first took as long or longer, every
            one 13 s with the mesh (docs/benchmarks.md). */
        constexpr std::size_t kInsertionsCheckedFirst = 2;

        /** Chains are compared by state from this depth on (chains reaching three targets): two
            chains of two targets share no state, as both arcs lie on the channel. From three on
            they may: the middle target reached from either of its turning points on the first
            arc, and the last from the first arc below both. */
        constexpr std::size_t kFirstComparedDepth = 2;

        /** True if \e least is below \e cost by more than the round-off margin for a best so far
            of \e best (never where there is none yet: the margin is relative to it). */
        bool cheaperBeyondRoundOff(double least, double cost, double best)
        {
            return best < std::numeric_limits<double>::infinity() && least < cost - limit::kStateMergeMargin * best;
        }

        /** The (first, second) target pairs a search starts from; second is -1 for one target. */
        std::vector<std::pair<int, int>> firstPairs(std::size_t n, const std::vector<int> *order)
        {
            std::vector<std::pair<int, int>> pairs;
            if (order != nullptr)
                pairs.emplace_back((*order)[0], n > 1 ? (*order)[1] : -1);
            else
                for (int first = 0; first < int(n); ++first)
                    for (int second = 0; second < int(n); ++second)
                        if (second != first || n == 1)
                            pairs.emplace_back(first, n > 1 ? second : -1);
            return pairs;
        }

        /** The roots of every (first, second) target pair, in firstPairs' order, each with the
            second target its rotation convention fixes (the one it grows towards first). */
        struct Roots
        {
            std::vector<int> nodes;
            std::vector<int> seconds;
        };

        /** Adds the roots of every pair. The roots through waypoints do not depend on the second
            target: built once per first target, they are listed again for its other pairs, with
            \e shareAimed as the same nodes, else as copies, the same nodes in the same places as
            if each pair had built its own. */
        Roots addAllRoots(const ChainGrowth &growth, CandidateTree &tree, const Eigen::Vector3d &port,
                          const std::vector<double> &rotations, const std::vector<int> *order, bool shareAimed)
        {
            struct AimedRoots
            {
                bool built{false};
                std::size_t from{0}, to{0};  // their nodes
                std::vector<int> roots;
            };
            std::vector<AimedRoots> aimed(growth.targets().size());
            Roots roots;
            for (const auto &[first, second] : firstPairs(growth.targets().size(), order))
            {
                growth.addFamilyRoots(tree, port, first, second, rotations, roots.nodes);
                AimedRoots &built = aimed[std::size_t(first)];
                if (!built.built)
                {
                    built.built = true;
                    built.from = tree.nodes.size();
                    const std::size_t count = roots.nodes.size();
                    growth.addAimedRoots(tree, port, first, roots.nodes);
                    built.to = tree.nodes.size();
                    built.roots.assign(roots.nodes.begin() + std::ptrdiff_t(count), roots.nodes.end());
                }
                else
                {
                    const int offset = shareAimed ? 0 : tree.appendCopy(built.from, built.to);
                    for (int root : built.roots)
                        roots.nodes.push_back(root + offset);
                }
                roots.seconds.resize(roots.nodes.size(), second);
            }
            return roots;
        }

        /** The targets a chain ending at \e node may reach next: \e rootSecond, the one its
            root's rotation convention fixed, at depth 0, the next of a fixed order, or any not
            reached yet. */
        /** Targets in increasing order, as a chain's reached mask leaves them: no allocation. */
        struct TargetList
        {
            std::array<int, 32> targets{};  // as many as an unsigned mask's bits
            std::size_t count{0};

            void add(int target)
            {
                targets[count++] = target;
            }
            const int *begin() const
            {
                return targets.data();
            }
            const int *end() const
            {
                return targets.data() + count;
            }
        };

        TargetList nextTargetsOf(const CandidateTree &tree, int node, std::size_t depth, std::size_t n,
                                 const std::vector<int> *order, int rootSecond)
        {
            TargetList next;
            if (order != nullptr)
                next.add((*order)[depth + 1]);
            else if (depth == 0)
                next.add(rootSecond);
            else
                for (int t = 0; t < int(n); ++t)
                    if ((tree.reachedMask(node) & (1u << unsigned(t))) == 0)
                        next.add(t);
            return next;
        }

        /** addChildren() by the streamlined enumeration where it applies (SearchSettings::
            fastEnumeration): the same nodes, their spins left to completeSpins() before chainOf(). */
        void addChildrenOf(const ChainGrowth &growth, CandidateTree &tree, int node, int target,
                           std::vector<int> &added, double ceiling = std::numeric_limits<double>::infinity(),
                           TurnCache *cache = nullptr, std::vector<ArcTurns::Turn *> *turnsAdded = nullptr)
        {
            if (growth.settings().fastEnumeration && growth.hasFastEnumeration())
                growth.addChildrenFast(tree, node, target, added, nullptr, 0, cache, turnsAdded);
            else
                growth.addChildren(tree, node, target, added, ceiling, cache);
        }

        /** A chain's key: its damage plus the bound on the damage still to come, shaved. */
        double keyFrom(double cost, double bound)
        {
            return cost + bound * (1.0 - kBoundSlack);
        }

        double keyOf(const ChainGrowth &growth, const CandidateTree &tree, int node)
        {
            return keyFrom(tree[node].cost, growth.remainingBound(tree, node));
        }

        /** \e nodes within the spin limit with their keys, in the order given, into \e result. */
        void keyed(const ChainGrowth &growth, const CandidateTree &tree, const std::vector<int> &nodes,
                   std::vector<std::pair<double, int>> &result)
        {
            result.clear();
            result.reserve(nodes.size());
            for (int node : nodes)
                if (growth.withinSpinLimit(tree, node))
                    result.emplace_back(keyOf(growth, tree, node), node);
        }

        std::vector<std::pair<double, int>> keyed(const ChainGrowth &growth, const CandidateTree &tree,
                                                  const std::vector<int> &nodes)
        {
            std::vector<std::pair<double, int>> result;
            keyed(growth, tree, nodes, result);
            return result;
        }

        /** Increasing key; ties keep the order given (with std::stable_sort). */
        bool byKey(const std::pair<double, int> &a, const std::pair<double, int> &b)
        {
            return a.first < b.first;
        }

        /** The roots' places in \e roots with their keys, in increasing key (ties keep the order
            given); a node listed for several pairs is keyed once. */
        std::vector<std::pair<double, std::size_t>> rankedRoots(const ChainGrowth &growth, const CandidateTree &tree,
                                                                const Roots &roots)
        {
            std::vector<double> keys(tree.nodes.size(), std::numeric_limits<double>::quiet_NaN());
            std::vector<std::pair<double, std::size_t>> ranked;
            ranked.reserve(roots.nodes.size());
            for (std::size_t i = 0; i < roots.nodes.size(); ++i)
            {
                const int node = roots.nodes[i];
                if (!growth.withinSpinLimit(tree, node))
                    continue;
                double &key = keys[std::size_t(node)];
                if (key != key)
                    key = keyOf(growth, tree, node);
                ranked.emplace_back(key, i);
            }
            std::stable_sort(ranked.begin(), ranked.end(), byKey);
            return ranked;
        }

        /** Increasing key, ties to the lower node: for nodes listed in increasing node (as a
            level of the beam is), the order a stable sort by key (byKey) gives. */
        bool byKeyThenNode(const std::pair<double, int> &a, const std::pair<double, int> &b)
        {
            return a.first < b.first || (a.first == b.first && a.second < b.second);
        }

        /** The beam: the \e width chains of \e level of least key that the validator allows
            (their earlier arcs were checked when they entered the beam one depth up), into
            \e beam in increasing key; false if \e stopPoll said stop first. Only the first
            width in rank order are sorted at first: the rest only if blocked chains among them
            leave the beam short (the order byKeyThenNode gives). */
        bool selectBeam(const ChainGrowth &growth, CandidateTree &tree, const std::vector<int> &level, unsigned width,
                        StopPoll &stopPoll, std::vector<int> &beam)
        {
            std::vector<std::pair<double, int>> ranked = keyed(growth, tree, level);
            std::size_t sorted = std::min<std::size_t>(width, ranked.size());
            std::nth_element(ranked.begin(), ranked.begin() + std::ptrdiff_t(sorted), ranked.end(), byKeyThenNode);
            std::sort(ranked.begin(), ranked.begin() + std::ptrdiff_t(sorted), byKeyThenNode);
            for (std::size_t k = 0; k < ranked.size() && beam.size() < width; ++k)
            {
                if (stopPoll())
                    return false;
                if (k == sorted)
                {
                    std::sort(ranked.begin() + std::ptrdiff_t(sorted), ranked.end(), byKeyThenNode);
                    sorted = ranked.size();
                }
                if (growth.isChainValid(tree, ranked[k].second))
                    beam.push_back(ranked[k].second);
            }
            return true;
        }

        /** The order with the target at \e from moved to \e to. */
        std::vector<int> moved(std::vector<int> order, std::size_t from, std::size_t to)
        {
            const int target = order[from];
            order.erase(order.begin() + std::ptrdiff_t(from));
            order.insert(order.begin() + std::ptrdiff_t(to), target);
            return order;
        }

        /** Every order one move of a target (to any other place) or one swap of two targets away,
            each once, moves first. */
        std::vector<std::vector<int>> neighbours(const std::vector<int> &order)
        {
            std::vector<std::vector<int>> result;
            const std::size_t n = order.size();
            auto addNew = [&result, &order](std::vector<int> candidate) {
                if (candidate != order && std::find(result.begin(), result.end(), candidate) == result.end())
                    result.push_back(std::move(candidate));
            };
            for (std::size_t from = 0; from < n; ++from)
                for (std::size_t to = 0; to < n; ++to)
                    addNew(moved(order, from, to));
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j)
                {
                    std::vector<int> swapped = order;
                    std::swap(swapped[i], swapped[j]);
                    addNew(std::move(swapped));
                }
            return result;
        }
    }  // namespace

    BranchAndBound::BranchAndBound(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                   const std::vector<double> &rotations, const StopRequest &stop)
      : growth_(growth), port_(port), rotations_(rotations), stop_(stop),
        stateHashes_(growth.settings().treeOfArcs, growth.settings().limits.maxSpins.has_value())
    {
    }

    void BranchAndBound::setIncumbent(const std::optional<InsertionChain> &incumbent)
    {
        incumbent_ = incumbent;
    }

    void BranchAndBound::startFromIncumbent()
    {
        best_ = bestPattern_ = std::numeric_limits<double>::infinity();
        tiedBest_ = tiedPattern_ = false;
        found_ = BestChains();
        if (!incumbent_)
            return;
        best_ = incumbent_->damage();
        found_.best = incumbent_;
        if (wantsPattern() && incumbent_->isPattern())
        {
            bestPattern_ = best_;
            found_.pattern = incumbent_;
        }
    }

    bool BranchAndBound::wantsPattern() const
    {
        const SearchSettings &settings = growth_.settings();
        return settings.alsoPattern && (settings.treeOfArcs || settings.maxIntermediateTurns > 0);
    }

    bool BranchAndBound::prunable(int node, double key) const
    {
        return key >= best_ && (!wantsPattern() || !tree_[node].pattern || key >= bestPattern_);
    }

    bool BranchAndBound::blocked(int node) const
    {
        for (int n = node; n >= 0; n = tree_[n].parent)
            if (tree_[n].valid == 0)
                return true;
        return false;
    }

    BestChains BranchAndBound::solve(const std::vector<int> *order)
    {
        order_ = order;
        tree_ = CandidateTree();
        stateHashes_.truncate(0);
        turns_.reset(growth_.targets().size());
        states_.clear();
        mergedAway_ = 0;
        expanded_ = 0;
        levels_.resize(growth_.targets().size());  // one per depth descend() reaches: never moved there
        startFromIncumbent();
        const Roots roots = addAllRoots(growth_, tree_, port_, rotations_, order_, true);
        const bool single = growth_.targets().size() == 1;
        for (const auto &[key, place] : rankedRoots(growth_, tree_, roots))
        {
            const int root = roots.nodes[place];
            if (exhausted())
                break;
            // Roots come in increasing key: once one can beat neither the best nor the best
            // pattern chain (where it is searched for), no later one can, but for the ties
            // among complete chains (one target). A root through a waypoint is no pattern
            // chain: it may be cut where a later pattern root is not.
            const double last = wantsPattern() ? bestPattern_ : best_;  // never below best_
            if (key > last || (key == last && !single))
                break;
            if (!prunable(root, key))
                descend(root, 0, roots.seconds[place]);
            else if (single)
                noteTie(root);
        }
        if (growth_.settings().alsoPattern && !wantsPattern())
            found_.pattern = found_.best;  // every chain is one of the paper's pattern
        return found_;
    }

    void BranchAndBound::descend(int node, std::size_t depth, int rootSecond)
    {
        const std::size_t n = growth_.targets().size();
        if (depth + 1 == n)
        {
            offerLeaf(node);
            return;
        }
        if (++expanded_ > nodeBudget_ || stop_())
            return;
        // Under a node budget what is grown decides the answer: the check would change it there.
        if (depth < kInsertionsCheckedFirst && nodeBudget_ == kNoBudget && !growth_.isChainValid(tree_, node))
            return;
        const bool merging = mergesAt(depth);
        const ChainState state = merging ? stateHashes_.stateOf(tree_, node) : ChainState{};
        if (merging && !admitState(node, state))
            return;
        // Children live above this mark and are dropped when the branch is done; the lists of
        // each depth are kept between calls, so that the search does not allocate.
        const std::size_t mark = tree_.nodes.size();
        const std::size_t turnsMark = turns_.mark();
        Level &level = levels_[depth];
        level.children.clear();
        level.turns.clear();
        // The paper's pattern never retracts past the last arc: nothing kept would be met again.
        TurnCache *turns = growth_.settings().treeOfArcs ? &turns_ : nullptr;
        // Paths through waypoints are never the pattern's: one that provably costs more than the
        // best so far would be cut by its key anyway, so it need not be built.
        for (int target : nextTargetsOf(tree_, node, depth, n, order_, rootSecond))
            addChildrenOf(growth_, tree_, node, target, level.children, best_, turns, &level.turns);
        rankChildren(level, depth + 2 == n);
        const std::vector<std::pair<double, int>> &ranked = level.ranked;
        for (const auto &[key, child] : ranked)
        {
            if (blocked(node) || exhausted())
                break;
            if (!prunable(child, key))
                descend(child, depth + 1);
            else if (depth + 2 == n)
                noteTie(child);  // a complete chain's key is its damage
        }
        // The turns found on this branch's arcs go first: the nodes at their places change next.
        turns_.release(turnsMark);
        tree_.nodes.resize(mark);
        stateHashes_.truncate(mark);
    }

    bool BranchAndBound::mergesAt(std::size_t depth) const
    {
        // A chain stands for its state only if it is valid, so each compared chain is checked:
        // only where checks are closed forms. With a mesh only the few chains a plan below had
        // checked could stand for theirs; that merged too little to pay (docs/benchmarks.md).
        return depth >= kFirstComparedDepth && nodeBudget_ == kNoBudget &&
               growth_.targets().size() >= growth_.settings().mergeStatesFrom && growth_.checksAreCheap();
    }

    bool BranchAndBound::admitState(int node, const ChainState &state)
    {
        if (dominated(state, node))
        {
            ++mergedAway_;
            return false;
        }
        // Only a valid chain may stand for its state; an invalid one has no valid completion.
        if (!growth_.isChainValid(tree_, node))
            return false;
        states_.record(state, tree_[node].cost, tree_[node].pattern);
        return true;
    }

    bool BranchAndBound::dominated(const ChainState &state, int node)
    {
        const ChainStateTable::Least least = states_.find(state);
        const double cost = tree_[node].cost;
        if (!cheaperBeyondRoundOff(least.any, cost, best_))
            return false;
        return !wantsPattern() || !tree_[node].pattern || cheaperBeyondRoundOff(least.pattern, cost, bestPattern_);
    }

    void BranchAndBound::rankChildren(Level &level, bool complete)
    {
        // A key is never below the chain's damage: a child that costs as much as the best so far
        // is cut whatever its bound, and needs none; only complete chains are kept, for the ties.
        level.turns.resize(level.children.size(), nullptr);  // none where the plain growth added them
        level.ranked.clear();
        for (std::size_t i = 0; i < level.children.size(); ++i)
        {
            const int child = level.children[i];
            if (!growth_.withinSpinLimit(tree_, child) || (!complete && prunable(child, tree_[child].cost)))
                continue;
            const double bound = level.turns[i] != nullptr ? growth_.remainingBound(tree_, child, *level.turns[i])
                                                           : growth_.remainingBound(tree_, child);
            level.ranked.emplace_back(keyFrom(tree_[child].cost, bound), child);
        }
        std::stable_sort(level.ranked.begin(), level.ranked.end(), byKey);
    }

    void BranchAndBound::offerLeaf(int node)
    {
        const double cost = tree_[node].cost;
        const bool better = cost < best_;
        const bool betterPattern = wantsPattern() && tree_[node].pattern && cost < bestPattern_;
        if (!(better || betterPattern))
            return noteTie(node);
        if (!growth_.isChainValid(tree_, node))
            return;
        if (!better)
            noteTie(node);
        growth_.completeSpins(tree_, node);
        const InsertionChain chain = tree_.chainOf(node, port_);
        if (better)
        {
            best_ = cost;
            found_.best = chain;
            tiedBest_ = false;
        }
        if (betterPattern)
        {
            bestPattern_ = cost;
            found_.pattern = chain;
            tiedPattern_ = false;
        }
    }

    void BranchAndBound::noteTie(int node)
    {
        const double cost = tree_[node].cost;
        const bool best = cost == best_ && !tiedBest_;
        const bool pattern = wantsPattern() && tree_[node].pattern && cost == bestPattern_ && !tiedPattern_;
        if ((best || pattern) && growth_.isChainValid(tree_, node))
        {
            tiedBest_ = tiedBest_ || best;
            tiedPattern_ = tiedPattern_ || pattern;
        }
    }

    std::optional<InsertionChain> beamSearch(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                             const std::vector<double> &rotations, unsigned width,
                                             const StopRequest &stop)
    {
        StopPoll stopPoll(stop);
        const std::size_t n = growth.targets().size();
        CandidateTree tree;
        const Roots roots = addAllRoots(growth, tree, port, rotations, nullptr, false);
        std::vector<int> level = roots.nodes;
        std::vector<int> rootSecond(tree.nodes.size(), -1);  // by node: the roots are nodes of their own
        for (std::size_t i = 0; i < roots.nodes.size(); ++i)
            rootSecond[std::size_t(roots.nodes[i])] = roots.seconds[i];
        std::size_t levelStart = 0;  // the level's nodes are the tree's from here on
        for (std::size_t depth = 0;; ++depth)
        {
            std::vector<int> beam;
            if (!selectBeam(growth, tree, level, width, stopPoll, beam))
                return std::nullopt;
            if (beam.empty())
                return std::nullopt;
            if (depth + 1 == n)
            {
                growth.completeSpins(tree, beam.front());
                return tree.chainOf(beam.front(), port);
            }
            // Only the beam's chains grow: the rest of the level is dropped, which keeps the tree
            // (and the memory it touches) to the beams of all depths and one level. Not where a
            // chain of the beam runs through waypoints: its arcs before the target are of this
            // level too.
            const auto grownBelow = [&tree, levelStart](int node) {
                return tree[node].parent < int(levelStart) && tree[node].branchFrom < int(levelStart);
            };
            if (std::all_of(beam.begin(), beam.end(), grownBelow))
            {
                if (depth == 0)
                {
                    std::vector<int> second;
                    for (int node : beam)
                        second.push_back(rootSecond[std::size_t(node)]);
                    rootSecond = std::move(second);
                }
                tree.keepOnly(levelStart, beam);
            }
            levelStart = tree.nodes.size();
            level.clear();
            for (int node : beam)
            {
                if (stopPoll())
                    return std::nullopt;
                const int second = depth == 0 ? rootSecond[std::size_t(node)] : -1;
                for (int target : nextTargetsOf(tree, node, depth, n, nullptr, second))
                    addChildrenOf(growth, tree, node, target, level);
            }
        }
    }

    InsertionChain improveOrder(const ChainGrowth &growth, const Eigen::Vector3d &port,
                                const std::vector<double> &rotations, InsertionChain start, std::size_t nodeBudget,
                                const StopRequest &stop)
    {
        StopPoll stopPoll(stop);
        auto bestFor = [&](const std::vector<int> &order, const InsertionChain &incumbent) {
            BranchAndBound search(growth, port, rotations, stop);
            search.setIncumbent(incumbent);
            search.setNodeBudget(nodeBudget);
            return *search.solve(&order).best;
        };
        InsertionChain current = bestFor(start.order, start);
        const std::size_t n = current.order.size();
        for (std::size_t pass = 0; pass < n * n; ++pass)
        {
            bool improved = false;
            for (const std::vector<int> &order : neighbours(current.order))
            {
                if (stopPoll.now())
                    return current;
                InsertionChain candidate = bestFor(order, current);
                if (candidate.damage() < current.damage())
                {
                    current = std::move(candidate);
                    improved = true;
                    break;
                }
            }
            if (!improved)
                break;
        }
        return current;
    }
}  // namespace needleplan::detail
