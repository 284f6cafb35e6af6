#include "needleplan/search/MultiTargetSearch.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/ReachabilityTori.h"
#include "needleplan/geometry/TurningPoint.h"

#include "needleplan/search/PortSweep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <numeric>

namespace needleplan
{
    namespace
    {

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

        /** The arcs of the first-arc family that leave the port into the tissue. */
        bool entersTissue(const Arc &first)
        {
            return first.e2.z() > 0.0;
        }

        /** True if \e arc keeps to the limits on any single arc. */
        bool withinArcLimits(const Arc &arc, const SearchLimits &limits)
        {
            if (limits.maxArcAngle && arc.angle > *limits.maxArcAngle)
                return false;
            return !limits.maxZ || arc.rangeAlong(Eigen::Vector3d::UnitZ()).second <= *limits.maxZ;
        }

        /** The paper's pattern allows later arcs a forward angle in (0, pi). */
        bool allowedForwardAngle(const Arc &arc)
        {
            return arc.angle > 0.0 && arc.angle < kPi;
        }
    }  // namespace

    /** Every complete chain from one port for one order, as a tree of arcs: node k's arc
        starts at a turning point on its parent's arc (or at the port, for a root). */
    struct MultiTargetSearch::CandidateTree
    {
        struct Node
        {
            Arc arc;
            int parent{-1};         // the node of the arc inserted before this one
            int branchFrom{-1};     // the node of the arc this one starts on
            double turnParam{0.0};  // on that arc
            double spin{0.0};       // at that turning point
            double cost{0.0};       // inserted length from the port to this arc's end
            double rotation{0.0};   // of the root's first arc
            signed char valid{-1};  // -1 not checked yet, 0 blocked, 1 allowed
        };
        std::vector<Node> nodes;
        std::vector<int> leaves;  // complete chains, in the order found

        int add(Node node)
        {
            nodes.push_back(std::move(node));
            return int(nodes.size()) - 1;
        }
    };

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
        if (targets_.empty() || targets_.size() > 10)
            throw std::invalid_argument("MultiTargetSearch: 1 to 10 targets are needed");
        if (settings_.rotationSamples < 1)
            throw std::invalid_argument("MultiTargetSearch: at least one rotation sample is needed");
        orders_ = allOrders(targets_.size());
    }

    void MultiTargetSearch::grow(CandidateTree &tree, int node, const std::vector<int> &order, std::size_t depth) const
    {
        if (depth + 1 == order.size())
        {
            tree.leaves.push_back(node);
            return;
        }
        const Eigen::Vector3d &target = targets_[order[depth + 1]];
        // The arcs the needle can retract to from the end of the last one, each up to where
        // it can go: the whole last arc, then each arc it grew from, up to its branch point.
        int on = node;
        double upTo = tree.nodes[std::size_t(node)].arc.angle;
        while (on >= 0)
        {
            Arc reachable = tree.nodes[std::size_t(on)].arc;
            reachable.angle = upTo;
            if (!settings_.reachabilityFilter || mayReach(reachable, target))
                for (const TurningPoint &tp : findTurningPoints(reachable, target))
                    // Near a double root the closed form loses digits: an arc that would miss its
                    // target by more than 1e-10 R (the replay allows 1e-9 R) is not offered.
                    if (tp.residual <= 1e-10 * radius_ && allowedForwardAngle(tp.next) &&
                        withinArcLimits(tp.next, settings_.limits) &&
                        !(settings_.limits.maxLength &&
                          tree.nodes[std::size_t(node)].cost + tp.next.length() > *settings_.limits.maxLength))
                    {
                        CandidateTree::Node child;
                        child.arc = tp.next;
                        child.parent = node;
                        child.branchFrom = on;
                        child.turnParam = tp.s;
                        child.spin = tp.spin;
                        child.cost = tree.nodes[std::size_t(node)].cost + tp.next.length();
                        child.rotation = tree.nodes[std::size_t(node)].rotation;
                        grow(tree, tree.add(child), order, depth + 1);
                    }
            if (!settings_.treeOfArcs)
                break;
            upTo = tree.nodes[std::size_t(on)].turnParam;
            on = tree.nodes[std::size_t(on)].branchFrom;
        }
    }

    unsigned MultiTargetSearch::spinsOf(const CandidateTree &tree, int leaf) const
    {
        // One spin per later arc, plus one spin back per arc retracted to its start on the way
        // to the arc the next one branches from.
        std::vector<int> path;
        for (int n = leaf; n >= 0; n = tree.nodes[std::size_t(n)].parent)
            path.push_back(n);
        unsigned spins = 0;
        for (std::size_t k = path.size() - 1; k-- > 0;)
        {
            const int branch = tree.nodes[std::size_t(path[k])].branchFrom;
            for (int on = path[k + 1]; on != branch; on = tree.nodes[std::size_t(on)].branchFrom)
                ++spins;
            ++spins;
        }
        return spins;
    }

    bool MultiTargetSearch::isChainValid(CandidateTree &tree, int leaf) const
    {
        // Each arc is checked at most once (chains share their first arcs) and only for chains
        // that could be the answer, cheapest first.
        for (int n = leaf; n >= 0; n = tree.nodes[std::size_t(n)].parent)
        {
            CandidateTree::Node &node = tree.nodes[std::size_t(n)];
            if (node.valid < 0)
                node.valid = validator_ == nullptr || validator_->isArcValid(node.arc) ? 1 : 0;
            if (node.valid == 0)
                return false;
        }
        return true;
    }

    InsertionChain MultiTargetSearch::chainOf(const CandidateTree &tree, int leaf, const Eigen::Vector3d &port,
                                              const std::vector<int> &order) const
    {
        std::vector<int> path;
        for (int n = leaf; n >= 0; n = tree.nodes[std::size_t(n)].parent)
            path.push_back(n);
        std::reverse(path.begin(), path.end());
        InsertionChain chain;
        chain.port = port;
        chain.order = order;
        chain.rotation = tree.nodes[std::size_t(path.front())].rotation;
        for (std::size_t k = 0; k < path.size(); ++k)
        {
            const CandidateTree::Node &node = tree.nodes[std::size_t(path[k])];
            chain.arcs.push_back(node.arc);
            if (k == 0)
                continue;
            chain.turnParams.push_back(node.turnParam);
            chain.spins.push_back(node.spin);
            if (settings_.treeOfArcs)
            {
                chain.parents.resize(path.size(), -1);
                chain.parents[k] = int(std::find(path.begin(), path.end(), node.branchFrom) - path.begin());
            }
        }
        return chain;
    }

    std::optional<InsertionChain> MultiTargetSearch::bestChain(const Eigen::Vector3d &port,
                                                               const std::vector<int> &order) const
    {
        return bestChains(port, order).best;
    }

    BestChains MultiTargetSearch::bestChains(const Eigen::Vector3d &port, const std::vector<int> &order) const
    {
        std::vector<double> rotations(settings_.rotationSamples);
        for (unsigned k = 0; k < settings_.rotationSamples; ++k)
            rotations[k] = rotationSample(k, settings_.rotationSamples);
        return bestChainsOver(port, order, rotations);
    }

    std::optional<InsertionChain> MultiTargetSearch::bestChainAt(const Eigen::Vector3d &port,
                                                                 const std::vector<int> &order, double rotation) const
    {
        return bestChainsOver(port, order, {rotation}).best;
    }

    bool MultiTargetSearch::isPatternChain(const CandidateTree &tree, int leaf)
    {
        for (int n = leaf; tree.nodes[std::size_t(n)].parent >= 0; n = tree.nodes[std::size_t(n)].parent)
            if (tree.nodes[std::size_t(n)].branchFrom != tree.nodes[std::size_t(n)].parent)
                return false;
        return true;
    }

    BestChains MultiTargetSearch::bestChainsOver(const Eigen::Vector3d &port, const std::vector<int> &order,
                                                 const std::vector<double> &rotations) const
    {
        const Eigen::Vector3d &first = targets_[order[0]];
        const FirstArcFamily family = order.size() > 1 ? FirstArcFamily(port, first, radius_, targets_[order[1]])
                                                       : FirstArcFamily(port, first, radius_);
        BestChains found;
        if (!family.exists())
            return found;
        // Enumerate every chain (closed-form turning points make that as cheap as pruning
        // would), then validate in order of damage: the first valid one is the answer, and
        // arcs of cheaper chains that turned out blocked are never checked twice.
        CandidateTree tree;
        const SearchLimits &limits = settings_.limits;
        for (double alpha : rotations)
        {
            const Arc arc = family.arcAt(alpha);
            if (entersTissue(arc) && withinArcLimits(arc, limits) &&
                !(limits.minEntryHeadingZ && arc.e2.z() < *limits.minEntryHeadingZ) &&
                !(limits.maxLength && arc.length() > *limits.maxLength))
            {
                CandidateTree::Node root;
                root.arc = arc;
                root.cost = arc.length();
                root.rotation = alpha;
                grow(tree, tree.add(root), order, 0);
            }
        }
        std::vector<int> ranked = tree.leaves;
        // Ties keep the chain found first (rotation index, then turning point in increasing s).
        std::stable_sort(ranked.begin(), ranked.end(), [&tree](int a, int b) {
            return tree.nodes[std::size_t(a)].cost < tree.nodes[std::size_t(b)].cost;
        });
        // The paper's pattern is a subset of the tree's chains, in the same relative order, so
        // one ranking gives both bests; the arcs' validity is shared between them.
        for (int leaf : ranked)
        {
            const bool pattern = !found.pattern && isPatternChain(tree, leaf);
            if ((found.best && !pattern) || (limits.maxSpins && spinsOf(tree, leaf) > *limits.maxSpins))
                continue;
            if (!isChainValid(tree, leaf))
                continue;
            if (!found.best)
                found.best = chainOf(tree, leaf, port, order);
            if (pattern && settings_.alsoPattern)
                found.pattern = chainOf(tree, leaf, port, order);
            if (found.pattern || !settings_.alsoPattern)
                break;
        }
        return found;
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
        result.maps.grid = grid;
        result.maps.orders = orders_;
        result.maps.perOrder = sweep.perOrder();
        result.maps.minimum = sweep.minimum();
        result.maps.bestOrder = sweep.bestOrder();
        if (const std::optional<std::size_t> best = sweep.bestPort())
        {
            result.best = sweep.chainAt(*best);
            result.bestPort = *best;
        }
        result.bestPattern = sweep.bestPattern();
        return result;
    }
}  // namespace needleplan
