#include "CandidateTree.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/ReachabilityTori.h"
#include "needleplan/geometry/TurningPoint.h"
#include "needleplan/search/RemainingDamageBound.h"

#include <algorithm>

namespace needleplan::detail
{
    namespace
    {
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

        bool withinLength(double cost, const SearchLimits &limits)
        {
            return !limits.maxLength || cost <= *limits.maxLength;
        }
    }  // namespace

    std::vector<Arc> CandidateTree::reachableArcs(int node) const
    {
        std::vector<Arc> arcs;
        double upTo = (*this)[node].arc.angle;
        for (int on = node; on >= 0; on = (*this)[on].branchFrom)
        {
            arcs.push_back((*this)[on].arc);
            arcs.back().angle = upTo;
            upTo = (*this)[on].turnParam;
        }
        return arcs;
    }

    unsigned CandidateTree::reachedMask(int node) const
    {
        unsigned mask = 0;
        for (int n = node; n >= 0; n = (*this)[n].parent)
            mask |= 1u << unsigned((*this)[n].target);
        return mask;
    }

    std::vector<int> CandidateTree::orderOf(int node) const
    {
        std::vector<int> order;
        for (int n = node; n >= 0; n = (*this)[n].parent)
            order.push_back((*this)[n].target);
        std::reverse(order.begin(), order.end());
        return order;
    }

    InsertionChain CandidateTree::chainOf(int node, const Eigen::Vector3d &port, bool treeOfArcs) const
    {
        std::vector<int> path;
        for (int n = node; n >= 0; n = (*this)[n].parent)
            path.push_back(n);
        std::reverse(path.begin(), path.end());
        InsertionChain chain;
        chain.port = port;
        chain.order = orderOf(node);
        chain.rotation = (*this)[path.front()].rotation;
        if (treeOfArcs)
            chain.parents.assign(path.size(), -1);
        for (std::size_t k = 0; k < path.size(); ++k)
        {
            const Node &n = (*this)[path[k]];
            chain.arcs.push_back(n.arc);
            if (k == 0)
                continue;
            chain.turnParams.push_back(n.turnParam);
            chain.spins.push_back(n.spin);
            if (treeOfArcs)
                chain.parents[k] = int(std::find(path.begin(), path.end(), n.branchFrom) - path.begin());
        }
        return chain;
    }

    ChainGrowth::ChainGrowth(double radius, const std::vector<Eigen::Vector3d> &targets,
                             const ArcValidator *validator, const SearchSettings &settings)
      : radius_(radius), targets_(targets), validator_(validator), settings_(settings)
    {
    }

    void ChainGrowth::addRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                               const std::vector<double> &rotations, std::vector<int> &added) const
    {
        const Eigen::Vector3d &target = targets_[std::size_t(first)];
        const FirstArcFamily family = second >= 0 ? FirstArcFamily(port, target, radius_, targets_[std::size_t(second)])
                                                  : FirstArcFamily(port, target, radius_);
        if (!family.exists())
            return;
        const SearchLimits &limits = settings_.limits;
        for (double alpha : rotations)
        {
            const Arc arc = family.arcAt(alpha);
            if (!entersTissue(arc) || !withinArcLimits(arc, limits) ||
                (limits.minEntryHeadingZ && arc.e2.z() < *limits.minEntryHeadingZ) ||
                !withinLength(arc.length(), limits))
                continue;
            CandidateTree::Node root;
            root.arc = arc;
            root.target = first;
            root.cost = arc.length();
            root.rotation = alpha;
            added.push_back(tree.add(root));
        }
    }

    void ChainGrowth::addChildren(CandidateTree &tree, int node, int target, std::vector<int> &added) const
    {
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        const SearchLimits &limits = settings_.limits;
        // The arcs the needle can retract to from the end of the last one, each up to where
        // it can go; retracting past j spins means j spins back before the new spin.
        int on = node;
        unsigned spinsBack = 0;
        double upTo = tree[node].arc.angle;
        while (on >= 0)
        {
            Arc reachable = tree[on].arc;
            reachable.angle = upTo;
            if (!settings_.reachabilityFilter || mayReach(reachable, point))
                for (const TurningPoint &tp : findTurningPoints(reachable, point))
                {
                    const double cost = tree[node].cost + tp.next.length();
                    // Near a double root the closed form loses digits: an arc that would miss its
                    // target by more than 1e-10 R (the replay allows 1e-9 R) is not offered.
                    if (tp.residual > 1e-10 * radius_ || !allowedForwardAngle(tp.next) ||
                        !withinArcLimits(tp.next, limits) || !withinLength(cost, limits))
                        continue;
                    CandidateTree::Node child;
                    child.arc = tp.next;
                    child.target = target;
                    child.parent = node;
                    child.branchFrom = on;
                    child.turnParam = tp.s;
                    child.spin = tp.spin;
                    child.cost = cost;
                    child.rotation = tree[node].rotation;
                    child.spins = tree[node].spins + spinsBack + 1;
                    child.pattern = tree[node].pattern && on == node;
                    added.push_back(tree.add(child));
                }
            if (!settings_.treeOfArcs)
                break;
            upTo = tree[on].turnParam;
            on = tree[on].branchFrom;
            ++spinsBack;
        }
    }

    bool ChainGrowth::isChainValid(CandidateTree &tree, int node) const
    {
        for (int n = node; n >= 0; n = tree[n].parent)
        {
            CandidateTree::Node &checked = tree[n];
            if (checked.valid < 0)
                checked.valid = validator_ == nullptr || validator_->isArcValid(checked.arc) ? 1 : 0;
            if (checked.valid == 0)
                return false;
        }
        return true;
    }

    std::vector<Arc> ChainGrowth::startArcs(const CandidateTree &tree, int node) const
    {
        return settings_.treeOfArcs ? tree.reachableArcs(node) : std::vector<Arc>{tree[node].arc};
    }

    double ChainGrowth::remainingBound(const CandidateTree &tree, int node) const
    {
        const unsigned reached = tree.reachedMask(node);
        std::vector<Eigen::Vector3d> remaining;
        for (std::size_t t = 0; t < targets_.size(); ++t)
            if ((reached & (1u << t)) == 0)
                remaining.push_back(targets_[t]);
        return remaining.empty() ? 0.0 : remainingDamageBound(startArcs(tree, node), remaining);
    }

    bool ChainGrowth::withinSpinLimit(const CandidateTree &tree, int node) const
    {
        return !settings_.limits.maxSpins || tree[node].spins <= *settings_.limits.maxSpins;
    }
}  // namespace needleplan::detail
