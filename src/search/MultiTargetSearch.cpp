#include "needleplan/search/MultiTargetSearch.h"

#include "needleplan/geometry/Angles.h"

#include "needleplan/search/PortSweep.h"

#include "CandidateTree.h"
#include "FixedOrderEnumeration.h"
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
        const detail::ChainGrowth growth(radius_, targets_, validator_, settings_);
        const bool cached = &rotations == &rotations_;
        return detail::FixedOrderEnumeration(growth, port, order, rotations, cached ? &rotationCos_ : nullptr,
                                             cached ? &rotationSin_ : nullptr)
            .solve();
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
