#include "needleplan/search/MultiTargetSearch.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"

#include "needleplan/search/PortSweep.h"

#include "CandidateTree.h"
#include "ChainCostBound.h"
#include "OrderSearch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <numeric>

namespace needleplan
{
    namespace
    {
        /** The most targets the exhaustive search takes: 8! = 40320 orders. */
        constexpr std::size_t kMaxExhaustiveTargets = limit::kMaxExhaustiveTargets;

        std::vector<std::vector<int>> allOrders(std::size_t n)
        {
            std::vector<int> order(n);
            std::iota(order.begin(), order.end(), 0);
            std::vector<std::vector<int>> orders;
            do
                orders.push_back(order);
            while (std::next_permutation(order.begin(), order.end()));
            return orders;
        }

        std::vector<double> rotationSamples(unsigned count)
        {
            std::vector<double> rotations(count);
            for (unsigned k = 0; k < count; ++k)
                rotations[k] = rotationSample(k, count);
            return rotations;
        }

        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** A rotation's floor is sharp up to this (relative) above the least floor so far. */
        constexpr double kFloorCutoffSlack = 1e-5;

        using Floors = std::vector<detail::ChainCostFloor>;
        using Floor = double detail::ChainCostFloor::*;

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
                std::stable_sort(sorted_.begin(), sorted_.end(),
                                 [this](int a, int b) { return valueOf(a) < valueOf(b); });
            }

            const Floors &floors_;
            Floor floor_;
            const std::vector<char> &evaluated_;
            std::array<int, 2> leastTwo_{-1, -1};
            bool sortedAll_{false};
            std::vector<int> sorted_;
            std::size_t next_{0};
        };

        /** A chain's last arc in bestChainsFast()'s ranking. */
        struct RankedArc
        {
            detail::ChainGrowth::LastArc arc;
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

        /** The floors (ChainCostBound) of \e family's first arcs at each rotation (cosines and
            sines by \e cosOf and \e sinOf) that \e growth allows; +infinity where none is. Each
            floor is sharp only below the least so far, and a little above it so that the chain
            that wins is sure to lie below. */
        template <class CosOf, class SinOf>
        void floorRotations(const detail::ChainGrowth &growth, const FirstArcFamily &family,
                            const std::vector<int> &order, CosOf cosOf, SinOf sinOf, Floors &floors)
        {
            const detail::ChainCostBound bound(growth.radius(), growth.targets(), growth.settings().treeOfArcs);
            const double endCos = std::cos(family.arcAngle()), endSin = std::sin(family.arcAngle());
            detail::ChainCostFloor cutoff{kInfinity, kInfinity};
            for (std::size_t k = 0; k < floors.size(); ++k)
            {
                floors[k] = {kInfinity, kInfinity};
                const Arc arc = family.arcAt(cosOf(k), sinOf(k));
                if (!growth.isAllowedFirstArc(arc))
                    continue;
                floors[k] = bound.floorFrom(arc, endCos, endSin, order, cutoff);
                if (!(floors[k].any >= 0.0 && floors[k].pattern >= 0.0))
                    floors[k] = {0.0, 0.0};  // not bounded: enumerated first
                cutoff.any = std::min(cutoff.any, floors[k].any * (1.0 + kFloorCutoffSlack));
                cutoff.pattern = std::min(cutoff.pattern, floors[k].pattern * (1.0 + kFloorCutoffSlack));
            }
        }

        int orderIndex(const std::vector<std::vector<int>> &orders, const std::vector<int> &order)
        {
            const auto found = std::find(orders.begin(), orders.end(), order);
            return found == orders.end() ? -1 : int(found - orders.begin());
        }

        /** The beam width of the quick plan a stopped port still gets: wide enough not to dead-end
            at the tissue's walls, narrow enough to take milliseconds. */
        constexpr unsigned kStoppedBeamWidth = 16;

        /** The tie rule of branch and bound: where other chains share the least damage, the
            beam's chain (\e beam) is the answer if it is one of them, else the first branch and
            bound met (its answer \e found). The same holds for the best chain of the paper's
            pattern; without a search of its own that is the best chain. */
        void preferAmongTies(BestChains &found, const std::optional<InsertionChain> &beam,
                             const detail::BranchAndBound &search)
        {
            if (!beam)
                return;
            if (search.tiedBest() && found.best && beam->damage() == found.best->damage())
                found.best = beam;
            if (!search.wantsPattern())
            {
                if (found.pattern)
                    found.pattern = found.best;
            }
            else if (search.tiedPattern() && found.pattern && beam->isPattern() &&
                     beam->damage() == found.pattern->damage())
                found.pattern = beam;
        }

        /** The node budget of each order's search in the local improvement. */
        constexpr std::size_t kImprovementBudget = 20000;
    }  // namespace

    MultiTargetSearch::MultiTargetSearch(double radius, std::vector<Eigen::Vector3d> targets,
                                         const ArcValidator *validator, SearchSettings settings)
      : radius_(radius)
      , targets_(std::move(targets))
      , validator_(validator)
      , settings_(std::move(settings))
      , orders_()
    {
        if (!(radius_ > 0.0) || !std::isfinite(radius_))
            throw std::invalid_argument("MultiTargetSearch: the radius must be a finite number > 0");
        if (targets_.empty() || targets_.size() > kMaxTargets)
            throw std::invalid_argument("MultiTargetSearch: 1 to " + std::to_string(kMaxTargets) +
                                        " targets are needed");
        if (settings_.orderSearch == OrderSearch::Exhaustive && targets_.size() > kMaxExhaustiveTargets)
            throw std::invalid_argument("MultiTargetSearch: the exhaustive order search takes at most " +
                                        std::to_string(kMaxExhaustiveTargets) + " targets");
        if (settings_.rotationSamples < 1)
            throw std::invalid_argument("MultiTargetSearch: at least one rotation sample is needed");
        if (settings_.beamWidth < 1)
            throw std::invalid_argument("MultiTargetSearch: the beam width must be at least 1");
        if (settings_.orderSearch == OrderSearch::Exhaustive)
            orders_ = allOrders(targets_.size());
        rotations_ = rotationSamples(settings_.rotationSamples);
        for (double alpha : rotations_)
        {
            rotationCos_.push_back(std::cos(alpha));
            rotationSin_.push_back(std::sin(alpha));
        }
    }

    std::optional<InsertionChain> MultiTargetSearch::bestChain(const Eigen::Vector3d &port,
                                                               const std::vector<int> &order) const
    {
        return bestChains(port, order).best;
    }

    BestChains MultiTargetSearch::bestChains(const Eigen::Vector3d &port, const std::vector<int> &order) const
    {
        return bestChainsOver(port, order, rotations_);
    }

    std::optional<InsertionChain> MultiTargetSearch::bestChainAt(const Eigen::Vector3d &port,
                                                                 const std::vector<int> &order, double rotation) const
    {
        if (settings_.orderSearch == OrderSearch::Exhaustive)
            return bestChainsOver(port, order, {rotation}).best;
        // Many targets: enumerating every chain of one order grows like n!, pruning does not.
        SearchSettings settings = settings_;
        settings.alsoPattern = false;
        const detail::ChainGrowth growth(radius_, targets_, validator_, settings);
        const std::vector<double> rotations{rotation};
        detail::BranchAndBound search(growth, port, rotations);
        return search.solve(&order).best;
    }

    BestChains MultiTargetSearch::bestChainsOver(const Eigen::Vector3d &port, const std::vector<int> &order,
                                                 const std::vector<double> &rotations) const
    {
        if (settings_.fastEnumeration && order.size() > 1 &&
            detail::ChainGrowth(radius_, targets_, validator_, settings_).hasFastEnumeration())
            return bestChainsFast(port, order, rotations);
        const detail::ChainGrowth growth(radius_, targets_, validator_, settings_);
        double ceiling = kInfinity;
        if (settings_.maxIntermediateTurns > 0 && settings_.curvatureBounds)
        {
            // The paper's pattern is a subset of these chains and cheap to search: its best
            // bounds the best from above, and the bounds then cut most of the paths through
            // waypoints unexplored. Every chain cut costs more than both bests, so neither
            // changes, ties included.
            SearchSettings pattern = settings_;
            pattern.treeOfArcs = false;
            pattern.maxIntermediateTurns = 0;
            pattern.alsoPattern = false;
            const detail::ChainGrowth patternGrowth(radius_, targets_, validator_, pattern);
            const BestChains best = bestChainsBelow(patternGrowth, port, order, rotations, kInfinity);
            if (best.best)
                ceiling = best.best->damage();
        }
        return bestChainsBelow(growth, port, order, rotations, ceiling);
    }

    namespace
    {
        /** Grows every chain continuing from \e node (the arc reaching order[depth]) that may
            cost \e ceiling or less, depth first, and gives each complete one to \e offer; each
            child's branch is dropped from \e tree once it is done. */
        template <class Offer>
        void growDepthFirst(detail::CandidateTree &tree, const detail::ChainGrowth &growth, int node,
                            const std::vector<int> &order, std::size_t depth, double ceiling, Offer &offer)
        {
            if (depth + 1 == order.size())
                return offer(node);
            std::vector<int> children;
            growth.addChildren(tree, node, order[depth + 1], children, ceiling);
            const std::size_t afterChildren = tree.nodes.size();
            for (int child : children)
            {
                if (!growth.provablyAbove(tree, child, ceiling))
                    growDepthFirst(tree, growth, child, order, depth + 1, ceiling, offer);
                tree.truncate(afterChildren);
            }
        }
    }  // namespace

    BestChains MultiTargetSearch::bestChainsBelow(const detail::ChainGrowth &growth, const Eigen::Vector3d &port,
                                                  const std::vector<int> &order, const std::vector<double> &rotations,
                                                  double ceiling) const
    {
        // Enumerate every chain (closed-form turning points make that as cheap as pruning
        // would), depth first: the answer is the valid chain of least damage, ties to the one
        // enumerated first (rotation index, then turning point in increasing s), which is the
        // first valid one in order of damage. Only a chain that beats the best so far is
        // checked, and a branch's nodes go once it is done: the tree holds only the chain being
        // grown and the siblings of its arcs.
        const bool alsoPattern = growth.settings().alsoPattern;
        BestChains found;
        double bestCost = kInfinity, bestPatternCost = kInfinity;
        detail::CandidateTree tree;
        auto offer = [&](int leaf) {
            const double cost = tree[leaf].cost;
            const bool better = cost < bestCost;
            const bool betterPattern = alsoPattern && tree[leaf].pattern && cost < bestPatternCost;
            if (!(better || betterPattern) || !growth.withinSpinLimit(tree, leaf) ||
                !growth.isChainValid(tree, leaf))
                return;
            growth.completeSpins(tree, leaf);
            if (better)
            {
                bestCost = cost;
                found.best = tree.chainOf(leaf, port);
            }
            if (betterPattern)
            {
                bestPatternCost = cost;
                found.pattern = tree.chainOf(leaf, port);
            }
        };
        std::vector<int> roots;
        growth.addRoots(tree, port, order[0], order.size() > 1 ? order[1] : -1, rotations, roots);
        const std::size_t afterRoots = tree.nodes.size();
        for (int root : roots)
        {
            if (!growth.provablyAbove(tree, root, ceiling))
                growDepthFirst(tree, growth, root, order, 0, ceiling, offer);
            tree.truncate(afterRoots);
        }
        return found;
    }

    BestChains MultiTargetSearch::bestChainsFast(const Eigen::Vector3d &port, const std::vector<int> &order,
                                                 const std::vector<double> &rotations) const
    {
        // bestChainsOver() ranks every chain by (cost, place in the enumeration) and takes the
        // first valid one. Here the chains up to the last target are built as there (by the
        // streamlined kernels, the same nodes), the last arcs only costed, and the ranking is
        // by (cost, rotation, parent's place, place among the parent's arcs): the enumeration's
        // order. A first arc without a chain to the end leaves nothing behind. The rotations
        // are enumerated in order of a floor on their chains' costs (ChainCostBound), and only
        // until the first valid chain in rank order costs less than every floor left: none left
        // can then rank before it.
        using LastArc = detail::ChainGrowth::LastArc;
        // Reused across calls: no allocation once the first ports have sized them.
        struct Scratch
        {
            detail::CandidateTree tree;
            std::vector<int> stack;
            std::vector<LastArc> arcs;
            std::vector<RankedArc> ranked;
            std::vector<detail::ChainCostFloor> floors;
            std::vector<char> evaluated;
        };
        thread_local Scratch scratch;
        detail::CandidateTree &tree = scratch.tree;
        std::vector<int> &stack = scratch.stack;
        std::vector<LastArc> &arcs = scratch.arcs;
        std::vector<RankedArc> &ranked = scratch.ranked;
        tree.truncate(0);
        stack.clear();
        ranked.clear();

        const detail::ChainGrowth growth(radius_, targets_, validator_, settings_);
        const int last = order.back();
        const Eigen::Vector3d &target = targets_[std::size_t(order[0])];
        // As addRoots(): alpha = 0 towards the second target (order has two targets at least here).
        const FirstArcFamily family(port, target, radius_, targets_[std::size_t(order[1])]);
        if (!family.exists())
            return {};
        const bool cached = &rotations == &rotations_;
        const double endCos = std::cos(family.arcAngle()), endSin = std::sin(family.arcAngle());
        const std::size_t count = rotations.size();
        auto cosOf = [&](std::size_t k) { return cached ? rotationCos_[k] : std::cos(rotations[k]); };
        auto sinOf = [&](std::size_t k) { return cached ? rotationSin_[k] : std::sin(rotations[k]); };

        // Floors first. On long orders, or with a single rotation (the refinement's), they
        // would cost more than they save: every rotation then has floor 0 and is enumerated.
        std::vector<detail::ChainCostFloor> &floors = scratch.floors;
        floors.resize(count);
        const bool floored =
            settings_.rotationFloors && order.size() <= detail::ChainCostBound::kFlooredTargets && count > 1;
        if (floored)
            floorRotations(growth, family, order, cosOf, sinOf, floors);
        else
            floors.assign(count, {0.0, 0.0});
        std::vector<char> &evaluated = scratch.evaluated;
        evaluated.assign(count, 0);
        RotationQueue anyQueue(floors, &detail::ChainCostFloor::any, evaluated);
        RotationQueue patternQueue(floors, &detail::ChainCostFloor::pattern, evaluated);
        for (std::size_t k = 0; k < count; ++k)
        {
            anyQueue.note(k);
            if (settings_.alsoPattern)
                patternQueue.note(k);
        }
        // Depth-first as grow(), down to the chains that reach all targets but the last; a root
        // comes with its turning points for the second target.
        std::array<double, 2> rootParams{};
        std::size_t rootCount = 0;
        int parents = 0, rotation = 0;
        auto descend = [&](auto &self, int node, std::size_t depth) -> void {
            if (depth + 2 == order.size())
            {
                arcs.clear();
                growth.lastArcs(tree, node, last, arcs);
                for (std::size_t a = 0; a < arcs.size(); ++a)
                    ranked.push_back({arcs[a], rotation, parents, int(a), -1});
                ++parents;
                return;
            }
            const std::size_t from = stack.size();
            if (depth == 0)
                growth.addChildrenFast(tree, node, order[1], stack, &rootParams, rootCount);
            else
                growth.addChildrenFast(tree, node, order[depth + 1], stack);
            const std::size_t to = stack.size();
            for (std::size_t i = from; i < to; ++i)
                self(self, stack[i], depth + 1);
            stack.resize(from);
        };
        detail::CandidateTree::Node root;
        detail::CandidateTree::Ends rootEnds;
        auto evaluate = [&](std::size_t k) {
            evaluated[k] = 1;
            if (!growth.familyRoot(family, order[0], rotations[k], cosOf(k), sinOf(k), endCos, endSin, order[1], root,
                                   rootEnds, rootParams, rootCount) ||
                rootCount == 0)
                return;  // with no turning point for the second target no chain goes on
            const std::size_t mark = tree.nodes.size(), before = ranked.size();
            parents = 0;
            rotation = int(k);
            descend(descend, tree.add(root, rootEnds), 0);
            if (ranked.size() == before)
                tree.truncate(mark);  // no chain reaches the last target: nothing refers to these
        };
        if (!floored)
            for (std::size_t k = 0; k < count; ++k)
                evaluate(k);  // all at once, in turn
        std::size_t sorted = 0, batch = 1;
        BestChains found;
        for (;;)
        {
            std::sort(ranked.begin() + std::ptrdiff_t(sorted), ranked.end(), ranksBefore);
            std::inplace_merge(ranked.begin(), ranked.begin() + std::ptrdiff_t(sorted), ranked.end(), ranksBefore);
            sorted = ranked.size();
            const double anyLeft = anyQueue.least();
            const double patternLeft = settings_.alsoPattern ? patternQueue.least() : kInfinity;
            // As bestChainsOver(): the first valid chain in rank order wins, once nothing left
            // to enumerate may rank before it.
            double undecided = kInfinity;
            for (RankedArc &leaf : ranked)
            {
                const bool forBest = !found.best;
                const bool forPattern = settings_.alsoPattern && !found.pattern && leaf.arc.pattern;
                if (!forBest && !(settings_.alsoPattern && !found.pattern))
                    break;
                if ((!forBest && !forPattern) ||
                    (settings_.limits.maxSpins && leaf.arc.spins > *settings_.limits.maxSpins))
                    continue;
                if (!(leaf.arc.cost < (forBest ? anyLeft : patternLeft)))
                {
                    undecided = leaf.arc.cost;
                    break;
                }
                if (leaf.valid < 0)
                {
                    const int node = growth.addLastArc(tree, leaf.arc, last);
                    leaf.valid = growth.isChainValid(tree, node) ? 1 : 0;
                    if (leaf.valid)
                        growth.completeSpins(tree, node);
                }
                if (!leaf.valid)
                    continue;
                const int node = leaf.arc.added;
                if (forBest)
                    found.best = tree.chainOf(node, port);
                if (forPattern)
                    found.pattern = tree.chainOf(node, port);
            }
            // Done once each answer is found or nothing left can give it one.
            const bool bestDone = found.best || anyLeft == kInfinity;
            const bool patternDone = !settings_.alsoPattern || found.pattern || patternLeft == kInfinity;
            if (bestDone && patternDone)
                break;
            // Enumerate every rotation that may rank before the leaf left undecided, or (none
            // was) the next few by floor, more each time.
            RotationQueue &queue = found.best ? patternQueue : anyQueue;
            for (std::size_t taken = 0;; ++taken)
            {
                const double least = queue.least();
                const bool enough = undecided < kInfinity ? !(least <= undecided) : taken == batch;
                if (least == kInfinity || (taken > 0 && enough))
                    break;
                evaluate(std::size_t(queue.front()));
            }
            if (undecided == kInfinity)
                batch *= 2;
        }
        return found;
    }

    BestChains MultiTargetSearch::bestChainsOverOrders(const Eigen::Vector3d &port, const StopRequest &stop,
                                                       bool *finished) const
    {
        detail::StopPoll stopPoll(stop);
        BestChains found;
        switch (settings_.orderSearch)
        {
            case OrderSearch::Exhaustive:
                for (const std::vector<int> &order : orders_)
                {
                    if (stopPoll.now())
                        break;
                    BestChains chains = bestChains(port, order);
                    if (chains.best && (!found.best || chains.best->damage() < found.best->damage()))
                        found.best = std::move(chains.best);
                    if (chains.pattern && (!found.pattern || chains.pattern->damage() < found.pattern->damage()))
                        found.pattern = std::move(chains.pattern);
                }
                break;
            case OrderSearch::BranchAndBound:
            {
                const detail::ChainGrowth growth(radius_, targets_, validator_, settings_);
                detail::BranchAndBound search(growth, port, rotations_, stop);
                found = search.solve();
                if (search.stopped())
                    stopPoll.now();
                else if (search.tiedBest() || search.tiedPattern())
                    preferAmongTies(found, detail::beamSearch(growth, port, rotations_, settings_.beamWidth, stop),
                                    search);
                break;
            }
            case OrderSearch::Beam:
            {
                found.best = beamChain(port, settings_, stop);
                if (settings_.alsoPattern)
                {
                    SearchSettings pattern = settings_;
                    pattern.treeOfArcs = false;
                    pattern.maxIntermediateTurns = 0;
                    const bool wider = settings_.treeOfArcs || settings_.maxIntermediateTurns > 0;
                    found.pattern = wider ? beamChain(port, pattern, stop) : found.best;
                }
                break;
            }
        }
        const bool stopped = stopPoll.now();
        if (stopped && settings_.orderSearch != OrderSearch::Exhaustive)
        {
            // Stopped before the beam completed a chain, or branch and bound early, when its plan
            // so far may be poor: a narrow beam takes milliseconds, and its plan is kept if better.
            const detail::ChainGrowth growth(radius_, targets_, validator_, settings_);
            std::optional<InsertionChain> quick = detail::beamSearch(growth, port, rotations_, kStoppedBeamWidth);
            if (quick && (!found.best || quick->damage() < found.best->damage()))
                found.best = std::move(quick);
        }
        if (finished != nullptr)
            *finished = !stopped;
        return found;
    }

    std::optional<InsertionChain> MultiTargetSearch::beamChain(const Eigen::Vector3d &port,
                                                               const SearchSettings &settings,
                                                               const StopRequest &stop) const
    {
        const detail::ChainGrowth growth(radius_, targets_, validator_, settings);
        return detail::beamSearch(growth, port, rotations_, settings.beamWidth, stop);
    }

    InsertionChain MultiTargetSearch::improveOrder(const InsertionChain &chain, bool withinPattern,
                                                   const StopRequest &stop) const
    {
        SearchSettings settings = settings_;
        settings.treeOfArcs = settings_.treeOfArcs && !withinPattern;
        if (withinPattern)
            settings.maxIntermediateTurns = 0;
        settings.alsoPattern = false;
        const detail::ChainGrowth growth(radius_, targets_, validator_, settings);
        return detail::improveOrder(growth, chain.port, rotations_, chain, kImprovementBudget, stop);
    }

    SearchResult MultiTargetSearch::run(const PortGrid &grid) const
    {
        std::vector<Eigen::Vector3d> ports(grid.size());
        for (std::size_t p = 0; p < ports.size(); ++p)
            ports[p] = grid.port(p);
        PortSweep sweep(*this, std::move(ports));
        PortSweep::Progress progress;
        if (settings_.progress)
            progress = [this](std::size_t done, std::size_t total, double) { settings_.progress(done, total); };
        sweep.advance(settings_.threads, {}, progress);

        SearchResult result;
        std::vector<std::optional<InsertionChain>> chains(grid.size());
        for (std::size_t p = 0; p < grid.size(); ++p)
            chains[p] = sweep.chainAt(p);
        if (const std::optional<std::size_t> best = sweep.bestPort())
        {
            // The sweep's best is the beam's answer improved at its port: the map shows it there.
            result.best = sweep.best();
            result.bestPort = *best;
            chains[*best] = result.best;
        }
        result.bestPattern = sweep.bestPattern();
        result.maps = damageMaps(grid, sweep.perOrder(), chains);
        return result;
    }

    DamageMaps MultiTargetSearch::damageMaps(const PortGrid &grid, const std::vector<std::vector<double>> &perOrder,
                                             const std::vector<std::optional<InsertionChain>> &chains) const
    {
        DamageMaps maps;
        maps.grid = grid;
        if (settings_.orderSearch == OrderSearch::Exhaustive)
        {
            maps.orders = orders_;
            maps.perOrder = perOrder;
        }
        else
        {
            // Only each port's best order is known: one map per order that is best somewhere.
            for (const std::optional<InsertionChain> &chain : chains)
                if (chain)
                    maps.orders.push_back(chain->order);
            std::sort(maps.orders.begin(), maps.orders.end());
            maps.orders.erase(std::unique(maps.orders.begin(), maps.orders.end()), maps.orders.end());
            maps.perOrder.assign(maps.orders.size(), std::vector<double>(grid.size(), kInfinity));
        }
        maps.minimum.assign(grid.size(), kInfinity);
        maps.bestOrder.assign(grid.size(), -1);
        for (std::size_t p = 0; p < grid.size(); ++p)
            if (chains[p])
            {
                maps.minimum[p] = chains[p]->damage();
                maps.bestOrder[p] = orderIndex(maps.orders, chains[p]->order);
                maps.perOrder[std::size_t(maps.bestOrder[p])][p] = maps.minimum[p];
            }
        return maps;
    }
}  // namespace needleplan
