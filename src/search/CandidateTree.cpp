#include "CandidateTree.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/BoundedTurningPoints.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/LateralReach.h"
#include "needleplan/geometry/ReachabilityTori.h"
#include "needleplan/geometry/TurningPoint.h"
#include "needleplan/search/RemainingDamageBound.h"

#include "../geometry/TurningPointCandidates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace needleplan::detail
{
    namespace
    {
        /** The arcs of the first-arc family that leave the port into the tissue. */
        bool entersTissue(const Arc &first)
        {
            return first.e2.z() > 0.0;
        }

        /** The larger of \e a and \e b; NaN if either is. */
        double largerOrNan(double a, double b)
        {
            return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::max(a, b);
        }

        /** How far \e arc breaks the limits on any single arc: the larger of its angle less the
            limit and its deepest z less the limit (-inf without them, NaN where either is). Each
            difference has the sign of its comparison, exactly, so the arc keeps to them where
            this is <= 0. */
        double arcLimitExcess(const Arc &arc, const SearchLimits &limits)
        {
            double excess = -std::numeric_limits<double>::infinity();
            if (limits.maxArcAngle)
                excess = largerOrNan(excess, arc.angle - *limits.maxArcAngle);
            if (limits.maxZ)
                excess = largerOrNan(excess, arc.rangeAlong(Eigen::Vector3d::UnitZ()).second - *limits.maxZ);
            return excess;
        }

        /** True if \e arc keeps to the limits on any single arc. */
        bool withinArcLimits(const Arc &arc, const SearchLimits &limits)
        {
            return arcLimitExcess(arc, limits) <= 0.0;
        }

        /** The paper's pattern allows later arcs a forward angle in (0, pi). */
        bool allowedForwardAngle(const Arc &arc)
        {
            return arc.angle > 0.0 && arc.angle < kPi;
        }

        constexpr double kNoCeiling = std::numeric_limits<double>::infinity();

        /** How far (in R) a leg's start found from the closed form's root directions, before
            acos and atan2, may lie from the one found after (candidateDirections: 1e-9): the
            cuts on legs give it that much room. */
        constexpr double kDirectionSlack = 1e-6;

        /** Shortest arc before an intermediate turn, radians. */
        constexpr double kMinLegAngle = 1e-6;

        /** The node of the arc that leaves arc \e branchFrom at \e tp after the chain ending at
            \e parent, to \e target (spins and pattern are the caller's). */
        CandidateTree::Node nodeFrom(const CandidateTree &tree, int parent, int branchFrom, const TurningPoint &tp,
                                     int target)
        {
            CandidateTree::Node node;
            node.arc = tp.next;
            node.target = target;
            node.parent = parent;
            node.branchFrom = branchFrom;
            node.turnParam = tp.s;
            node.spin = tp.spin;
            node.cost = tree[parent].cost + tp.next.length();
            node.rotation = tree[parent].rotation;
            return node;
        }

        bool withinLength(double cost, const SearchLimits &limits)
        {
            return !limits.maxLength || cost <= *limits.maxLength;
        }

        /** turningPointAt()'s first steps at \e s, by the very same operations, with the sine
            and cosine of \e s computed once (Arc::pointAt() and headingAt() spelled out): the
            point and heading there, and the target's offset along (a) and across (b, across)
            the heading. False where turningPointAt() fails (the target on the heading line). */
        struct TurnOffset
        {
            double cosS{0.0}, sinS{0.0};
            Eigen::Vector3d point, heading, across;
            double a{0.0}, b{0.0};
        };

        bool turnOffsetAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurnOffset &t)
        {
            t.cosS = std::cos(s);
            t.sinS = std::sin(s);
            t.point = arc.center + arc.radius * (arc.e1 * t.cosS + arc.e2 * t.sinS);
            t.heading = -arc.e1 * t.sinS + arc.e2 * t.cosS;
            const Eigen::Vector3d d = target - t.point;
            t.a = d.dot(t.heading);
            t.across = d - t.a * t.heading;
            t.b = t.across.norm();
            return t.b > 1e-14 * std::max(d.norm(), arc.radius);
        }

        /** turningPointAt(arc, s, target, out) by the very same operations but the spin, which is
            left unknown, and the cosine and sine of the new arc's angle for the screen of its
            own turning points. */
        bool fastTurningPointAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurningPoint &out,
                                double &endCos, double &endSin, double &cosS, double &sinS)
        {
            TurnOffset t;
            if (!turnOffsetAt(arc, s, target, t))
                return false;
            const double r = arc.radius;
            const Eigen::Vector3d m = t.across / t.b;
            out.s = s;
            out.next.radius = r;
            out.next.center = t.point + r * m;
            out.next.e1 = -m;
            out.next.e2 = t.heading;
            out.next.angle = wrapToTwoPi(std::atan2(t.a, r - t.b));
            out.spin = CandidateTree::kUnknown;  // only a winning chain needs it: completeSpins()
            const double h = std::hypot(t.a, r - t.b);
            out.residual = std::abs(h - r);
            endCos = (r - t.b) / h;
            endSin = t.a / h;
            cosS = t.cosS;
            sinS = t.sinS;
            return true;
        }

        /** The turn \e kept holds at \e s (found the same way on the same circle), or else
            fastTurningPointAt(arc, s, target), kept there if it has room, else in \e scratch. */
        ArcTurns::Turn &turnAt(ArcTurns *kept, const Arc &arc, double s, const Eigen::Vector3d &target,
                               ArcTurns::Turn &scratch)
        {
            ArcTurns::Turn *turn = &scratch;
            if (kept != nullptr)
            {
                if (ArcTurns::Turn *known = kept->at(s))
                    return *known;
                if (ArcTurns::Turn *room = kept->room(s))
                    turn = room;
            }
            turn->s = s;
            turn->found = fastTurningPointAt(arc, s, target, turn->tp, turn->endCos, turn->endSin, turn->cosS,
                                             turn->sinS);
            return *turn;
        }

        /** The forward angle and residual turningPointAt(arc, s, target) gives its new arc, by
            the very same operations, without the new arc's frame and spin; false where
            turningPointAt() fails. */
        bool turningAngleAt(const Arc &arc, double s, const Eigen::Vector3d &target, double &angle, double &residual)
        {
            TurnOffset t;
            if (!turnOffsetAt(arc, s, target, t))
                return false;
            const double r = arc.radius;
            angle = wrapToTwoPi(std::atan2(t.a, r - t.b));
            residual = std::abs(std::hypot(t.a, r - t.b) - r);
            return true;
        }
    }  // namespace

    std::vector<Arc> CandidateTree::reachableArcs(int node) const
    {
        std::vector<Arc> arcs;
        reachableArcs(node, arcs);
        return arcs;
    }

    void CandidateTree::reachableArcs(int node, std::vector<Arc> &arcs) const
    {
        double upTo = (*this)[node].arc.angle;
        for (int on = node; on >= 0; on = (*this)[on].branchFrom)
        {
            arcs.push_back((*this)[on].arc);
            arcs.back().angle = upTo;
            upTo = (*this)[on].turnParam;
        }
    }

    void CandidateTree::reachableChannel(int node, std::vector<Arc> &arcs, std::vector<Segment> &segments) const
    {
        double upTo = insertionOf(node).endParam();
        for (int on = node; on >= 0; on = (*this)[on].branchFrom)
        {
            const CsPath insertion = insertionOf(on);
            Arc arc = insertion.arc;
            arc.angle = std::min(upTo, arc.angle);
            if (arc.angle > 0.0 || insertion.straight == 0.0)
                arcs.push_back(arc);
            if (insertion.straight > 0.0 && upTo > insertion.arc.angle)
                segments.push_back({insertion.arc.end(), insertion.frameAt(upTo).position()});
            upTo = (*this)[on].turnParam;
        }
    }

    void CandidateTree::keepOnly(std::size_t from, std::vector<int> &kept)
    {
        // The kept nodes may lie anywhere above \e from, in any order: copied out, then back.
        std::vector<Node> keptNodes;
        std::vector<Ends> keptEnds;
        keptNodes.reserve(kept.size());
        keptEnds.reserve(kept.size());
        for (int n : kept)
        {
            keptNodes.push_back(nodes[std::size_t(n)]);
            keptEnds.push_back(endsOf(n));
        }
        nodes.resize(from);
        ends.resize(std::min(ends.size(), from));
        for (std::size_t k = 0; k < kept.size(); ++k)
            kept[k] = add(keptNodes[k], keptEnds[k]);
    }

    int CandidateTree::appendCopy(std::size_t from, std::size_t to)
    {
        const int offset = int(nodes.size() - from);
        auto moved = [from, offset](int link) { return link >= int(from) ? link + offset : link; };
        for (std::size_t n = from; n < to; ++n)
        {
            Node copy = nodes[n];  // a copy: add() may move the nodes
            copy.parent = moved(copy.parent);
            copy.branchFrom = moved(copy.branchFrom);
            if (n < ends.size())
                add(copy, ends[n]);
            else
                add(copy);
        }
        return offset;
    }

    std::vector<int> CandidateTree::orderOf(int node) const
    {
        std::vector<int> order;
        for (int n = node; n >= 0; n = (*this)[n].parent)
            if ((*this)[n].target >= 0)
                order.push_back((*this)[n].target);
        std::reverse(order.begin(), order.end());
        return order;
    }

    InsertionChain CandidateTree::chainOf(int node, const Eigen::Vector3d &port) const
    {
        std::vector<int> path;
        for (int n = node; n >= 0; n = (*this)[n].parent)
            path.push_back(n);
        std::reverse(path.begin(), path.end());
        InsertionChain chain;
        chain.port = port;
        chain.order = orderOf(node);
        chain.rotation = (*this)[path.front()].rotation;
        for (std::size_t k = 0; k < path.size(); ++k)
        {
            const Node &n = (*this)[path[k]];
            ChainArc arc;
            arc.arc = n.arc;
            arc.straight = n.straight;
            arc.target = n.target;
            if (k > 0)
            {
                // The arc it starts on is on the path: the one before, or one it grew from.
                arc.startsOn = int(std::find(path.begin(), path.end(), n.branchFrom) - path.begin());
                arc.turnParam = n.turnParam;
                arc.spin = n.spin;
            }
            chain.arcs.push_back(arc);
        }
        return chain;
    }

    ChainGrowth::ChainGrowth(double radius, const std::vector<Eigen::Vector3d> &targets,
                             const ArcValidator *validator, const SearchSettings &settings)
      : radius_(radius), targets_(targets), validator_(validator), settings_(settings)
    {
        const std::size_t n = targets_.size();
        targetDistances_.resize(n * n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                targetDistances_[i * n + j] = (targets_[i] - targets_[j]).norm();
        if (settings_.maxIntermediateTurns > 0)
            for (const Eigen::Vector3d &waypoint : settings_.waypoints)
            {
                waypointColumns_.x.push_back(waypoint.x());
                waypointColumns_.y.push_back(waypoint.y());
                waypointColumns_.z.push_back(waypoint.z());
            }
    }

    bool ChainGrowth::isAllowedFirstArc(const Arc &arc) const
    {
        const SearchLimits &limits = settings_.limits;
        return entersTissue(arc) && withinArcLimits(arc, limits) &&
               !(limits.minEntryHeadingZ && arc.e2.z() < *limits.minEntryHeadingZ) &&
               withinLength(arc.length(), limits);
    }

    void ChainGrowth::addRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                               const std::vector<double> &rotations, std::vector<int> &added) const
    {
        addFamilyRoots(tree, port, first, second, rotations, added);
        addAimedRoots(tree, port, first, added);
    }

    void ChainGrowth::addFamilyRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                                     const std::vector<double> &rotations, std::vector<int> &added) const
    {
        if (bounded() || settings_.entryHeading)
            addStraightRoot(tree, port, first, second, added);
        if (settings_.entryHeading)
            return;  // a template holds the heading: no family of first arcs
        // With bounded curvature too: each of these arcs is the shortest insertion from its own
        // heading, and they keep every plan of the paper's model on offer.
        const Eigen::Vector3d &target = targets_[std::size_t(first)];
        const FirstArcFamily family = second >= 0 ? FirstArcFamily(port, target, radius_, targets_[std::size_t(second)])
                                                  : FirstArcFamily(port, target, radius_);
        if (family.exists())
            for (double alpha : rotations)
            {
                const Arc arc = family.arcAt(alpha);
                if (!isAllowedFirstArc(arc))
                    continue;
                CandidateTree::Node root;
                root.arc = arc;
                root.target = first;
                root.cost = arc.length();
                root.rotation = alpha;
                added.push_back(tree.add(root));
            }
    }

    void ChainGrowth::addAimedRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first,
                                    std::vector<int> &added) const
    {
        if (settings_.entryHeading || settings_.maxIntermediateTurns == 0)
            return;
        // Paths with intermediate turns start with an arc from the port aimed at a waypoint.
        for (const Eigen::Vector3d &waypoint : settings_.waypoints)
        {
            const FirstArcFamily aimed(port, waypoint, radius_);
            if (!aimed.exists())
                continue;
            for (unsigned k = 0; k < settings_.intermediateRotations; ++k)
            {
                const double alpha = rotationSample(k, settings_.intermediateRotations);
                const Arc arc = aimed.arcAt(alpha);
                const std::optional<double> &minHeadingZ = settings_.limits.minEntryHeadingZ;
                if (!entersTissue(arc) || (minHeadingZ && arc.e2.z() < *minHeadingZ))
                    continue;
                Leg leg;
                leg.arc = extendedLeg(arc);
                leg.rotation = alpha;
                std::vector<Leg> legs{leg};
                addLegs(tree, -1, legs, first, settings_.maxIntermediateTurns - 1, kNoCeiling, added);
            }
        }
    }

    Eigen::Vector3d ChainGrowth::coneHeading(const Eigen::Vector3d &direction) const
    {
        const std::optional<double> &minZ = settings_.limits.minEntryHeadingZ;
        if (!minZ || direction.z() >= *minZ)
            return direction;
        // The heading of the cone z = cos(limit) nearest to the direction: in the plane of the
        // skin normal and the direction. Its horizontal part is not 0, as direction.z() < 1.
        const Eigen::Vector3d horizontal = Eigen::Vector3d(direction.x(), direction.y(), 0.0).normalized();
        return *minZ * Eigen::Vector3d::UnitZ() + std::sqrt(std::max(0.0, 1.0 - *minZ * *minZ)) * horizontal;
    }

    void ChainGrowth::addStraightRoot(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                                      std::vector<int> &added) const
    {
        // Every CS path is the shortest path from its heading, and its length grows with the
        // angle between the heading and the target (docs/geometry.md): the best heading the
        // entry cone allows is the direction itself, or the cone's nearest heading to it.
        const Eigen::Vector3d &target = targets_[std::size_t(first)];
        const Eigen::Vector3d chord = target - port;
        if (!(chord.norm() > 0.0))
            return;
        const Eigen::Vector3d heading =
            settings_.entryHeading ? *settings_.entryHeading : coneHeading(chord.normalized());
        const std::optional<double> &minZ = settings_.limits.minEntryHeadingZ;
        // The cone's own heading may fall an ulp below it: the limit is checked with that slack.
        if (!(heading.z() > 0.0) || (minZ && heading.z() < *minZ - 1e-12))
            return;
        // The bevel only names the spin of later turns: towards the next target where defined.
        Eigen::Vector3d bevel = heading.unitOrthogonal();
        if (second >= 0)
        {
            const Eigen::Vector3d towards = targets_[std::size_t(second)] - port;
            const Eigen::Vector3d across = towards - towards.dot(heading) * heading;
            if (across.norm() > 1e-9 * towards.norm())
                bevel = across.normalized();
        }
        const CsPath path = shortestCsPath(TipFrame(port, heading, bevel), target, radius_);
        // Constant curvature from a template: only an arc of radius R that reaches the target.
        const bool allowed = bounded() || path.straight <= limit::kTurningPointResidual * radius_;
        if (!allowed || !path.reachable || !(path.arc.angle < kPi) || !withinInsertionLimits(path.arc, path.straight) ||
            !withinLength(path.length(), settings_.limits))
            return;
        CandidateTree::Node root;
        root.arc = path.arc;
        root.straight = path.straight;
        root.target = first;
        root.cost = path.length();
        added.push_back(tree.add(root));
    }

    bool ChainGrowth::withinInsertionLimits(const Arc &arc, double straight) const
    {
        return insertionLimitExcess(arc, straight) <= 0.0;
    }

    double ChainGrowth::insertionLimitExcess(const Arc &arc, double straight) const
    {
        const SearchLimits &limits = settings_.limits;
        const double excess = arcLimitExcess(arc, limits);
        if (!limits.maxZ)
            return excess;
        // A straight piece turns nothing; its deepest point is one of its ends.
        const double endZ = arc.end().z() + straight * arc.headingAt(arc.angle).z();
        return largerOrNan(excess, endZ - *limits.maxZ);
    }

    void ChainGrowth::addBoundedChildren(CandidateTree &tree, int node, int target, std::vector<int> &added,
                                         TurnCache *cache) const
    {
        int on = node;
        unsigned spinsBack = 0;
        double upTo = tree.insertionOf(node).endParam();
        while (on >= 0)
        {
            for (const auto &[u, path] : boundedPathsFrom(tree, on, upTo, target, cache))
            {
                const double cost = tree[node].cost + path.length();
                if (!withinLength(cost, settings_.limits))
                    continue;
                CandidateTree::Node child;
                child.arc = path.arc;
                child.straight = path.straight;
                child.target = target;
                child.parent = node;
                child.branchFrom = on;
                child.turnParam = u;
                child.spin = path.spin;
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

    const std::vector<std::pair<double, CsPath>> &ChainGrowth::boundedPathsFrom(const CandidateTree &tree, int on,
                                                                               double upTo, int target,
                                                                               TurnCache *cache) const
    {
        // The paths depend on the insertion, the cut and the target alone: a depth-first search
        // keeps them for the chains below that retract to the same cut.
        ArcTurns *kept = cache != nullptr ? cache->find(on, target) : nullptr;
        if (kept != nullptr)
            if (const ArcTurns::BoundedCut *cut = kept->cutAt(upTo))
                return cut->paths;
        if (cache != nullptr && kept == nullptr)
            kept = &cache->addBounded(on, target);
        std::vector<std::pair<double, CsPath>> &paths = kept != nullptr ? kept->newCut(upTo).paths : boundedPaths_;
        paths.clear();
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        const CsPath channel = tree.insertionOf(on);
        for (double u : turningPointsWithinLimits(channel, upTo, point))
        {
            const CsPath path = shortestCsPath(channel.frameAt(u), point, radius_);
            // A zero-length insertion would be a target on the channel itself.
            if (path.reachable && path.arc.angle < kPi && path.length() > limit::kCoincidenceTolerance * radius_ &&
                withinInsertionLimits(path.arc, path.straight))
                paths.emplace_back(u, path);
        }
        return paths;
    }

    std::vector<double> ChainGrowth::turningPointsWithinLimits(const CsPath &channel, double upTo,
                                                               const Eigen::Vector3d &target) const
    {
        const SearchLimits &limits = settings_.limits;
        if (!limits.maxArcAngle && !limits.maxZ)
            return boundedTurningPoints(channel, upTo, target);
        return boundedTurningPoints(channel, upTo, target, [this](const CsPath &path) {
            return insertionLimitExcess(path.arc, path.straight);
        });
    }

    Arc ChainGrowth::extendedLeg(Arc arc)
    {
        // A waypoint only aims the arc: the turn may come anywhere on its forward half circle.
        arc.angle = kPi * (1.0 - 1e-9);
        return arc;
    }

    void ChainGrowth::addLegs(CandidateTree &tree, int node, std::vector<Leg> &legs, int target, unsigned turnsLeft,
                              double ceiling, std::vector<int> &added) const
    {
        if (turnsLeft > 0 && legProvablyAbove(tree, node, legs.back().arc, target, ceiling))
            return;
        const Arc last = legs.back().arc;  // a copy: legs grows below
        // A leg is half a circle: the screen rules out the roots on its far half.
        constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
        for (const TurningPoint &tp :
             screenedTurningPointsWithoutSpin(last, targets_[std::size_t(target)], kUnknown, kUnknown))
            if (isUsableTurn(tp) && !(pathCost(tree, node, legs, tp) > ceiling))
                commitLegs(tree, node, legs, tp, target, added);
        if (turnsLeft == 0)
            return;
        for (const Eigen::Vector3d &waypoint : settings_.waypoints)
            for (const TurningPoint &tp : screenedAimingTurns(last, waypoint, kUnknown, kUnknown))
            {
                if (!isUsableAim(tp))
                    continue;
                legs.back().end = tp.s;
                Leg next;
                next.arc = extendedLeg(tp.next);
                next.turnParam = tp.s;
                if (!mayReachWithin(legBudget(tree, node, legs, ceiling), next.arc, target))
                    continue;
                legs.push_back(next);
                addLegs(tree, node, legs, target, turnsLeft - 1, ceiling, added);
                legs.pop_back();
            }
    }

    double ChainGrowth::pathCost(const CandidateTree &tree, int node, const std::vector<Leg> &legs,
                                 const TurningPoint &last)
    {
        // commitLegs()'s sums, in its order: the same double as the child's cost.
        double cost = node >= 0 ? tree[node].cost : 0.0;
        for (std::size_t i = 0; i < legs.size(); ++i)
            cost += legs[i].arc.radius * (i + 1 < legs.size() ? legs[i].end : last.s);
        return cost + last.next.length();
    }

    bool ChainGrowth::isUsableTurn(const TurningPoint &tp) const
    {
        return isUsableAim(tp) && allowedForwardAngle(tp.next);
    }

    bool ChainGrowth::isUsableAim(const TurningPoint &tp) const
    {
        // A turn right at the leg's start would be two spins in one place: no intermediate turn.
        return tp.residual <= limit::kTurningPointResidual * radius_ && tp.s > kMinLegAngle;
    }

    void ChainGrowth::commitLegs(CandidateTree &tree, int node, const std::vector<Leg> &legs, const TurningPoint &last,
                                 int target, std::vector<int> &added) const
    {
        const SearchLimits &limits = settings_.limits;
        const std::size_t mark = tree.nodes.size();
        int previous = node;
        for (std::size_t i = 0; i < legs.size(); ++i)
        {
            const Leg &leg = legs[i];
            CandidateTree::Node via;
            via.arc = leg.arc;
            via.arc.angle = i + 1 < legs.size() ? legs[i].end : last.s;
            via.target = -1;
            via.parent = previous;
            via.branchFrom = i == 0 ? leg.branchFrom : previous;
            via.turnParam = leg.turnParam;
            // The spin at the turn is left to completeSpins() (none at the port).
            via.spin = via.branchFrom >= 0 ? CandidateTree::kUnknown : 0.0;
            via.cost = (previous >= 0 ? tree[previous].cost : 0.0) + via.arc.length();
            via.rotation = previous >= 0 ? tree[previous].rotation : leg.rotation;
            via.spins = previous < 0 ? 0 : tree[previous].spins + (i == 0 ? leg.spinsBack : 0) + 1;
            via.pattern = false;
            if (!withinArcLimits(via.arc, limits) || !withinLength(via.cost, limits) ||
                (previous < 0 && !isAllowedFirstArc(via.arc)))
            {
                tree.nodes.resize(mark);
                return;
            }
            previous = tree.add(via);
        }
        CandidateTree::Node child = nodeFrom(tree, previous, previous, last, target);  // spin left unknown
        child.spins = tree[previous].spins + 1;
        child.pattern = false;
        if (!withinArcLimits(child.arc, limits) || !withinLength(child.cost, limits))
        {
            tree.nodes.resize(mark);
            return;
        }
        added.push_back(tree.add(child));
    }

    void ChainGrowth::addChildren(CandidateTree &tree, int node, int target, std::vector<int> &added,
                                  double ceiling, TurnCache *cache) const
    {
        if (bounded())
            return addBoundedChildren(tree, node, target, added, cache);
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        const std::optional<NextTargetBound> rest = restBound(tree, node, target, ceiling);
        forEachStartArc(tree, node, [&](int on, const Arc &reachable, double, double, unsigned spinsBack) {
            if (!settings_.reachabilityFilter || mayReach(reachable, point))
                for (const TurningPoint &tp : turningPointsWithoutSpin(reachable, point))
                    if (const std::optional<CandidateTree::Node> child =
                            acceptedChild(tree, node, on, tp, target, spinsBack))
                        added.push_back(tree.add(*child));
            // Every path through a waypoint leaves this arc along its heading.
            if (settings_.maxIntermediateTurns > 0 && !legProvablyAbove(tree, node, reachable, target, ceiling))
                addLegsFromChannel(tree, node, on, reachable, spinsBack, target, ceiling, rest ? &*rest : nullptr,
                                   added);
        });
    }

    std::optional<CandidateTree::Node> ChainGrowth::acceptedChild(const CandidateTree &tree, int node, int on,
                                                                  const TurningPoint &tp, int target,
                                                                  unsigned spinsBack) const
    {
        const SearchLimits &limits = settings_.limits;
        const double cost = tree[node].cost + tp.next.length();
        // Near a double root the closed form loses digits: an arc that would miss its target by
        // more than 1e-10 R (the replay allows 1e-9 R) is not offered.
        if (tp.residual > limit::kTurningPointResidual * radius_ || !allowedForwardAngle(tp.next) ||
            !withinArcLimits(tp.next, limits) || !withinLength(cost, limits))
            return std::nullopt;
        CandidateTree::Node child = nodeFrom(tree, node, on, tp, target);
        child.spins = tree[node].spins + spinsBack + 1;
        child.pattern = tree[node].pattern && on == node;
        return child;
    }

    bool ChainGrowth::familyRoot(const FirstArcFamily &family, int first, double alpha, double cosAlpha,
                                 double sinAlpha, double endCos, double endSin, int next, CandidateTree::Node &root,
                                 CandidateTree::Ends &ends, std::array<double, 2> &params, std::size_t &count) const
    {
        const Arc arc = family.arcAt(cosAlpha, sinAlpha);
        if (!isAllowedFirstArc(arc))
            return false;
        count = screenedTurningPointCandidates(arc, targets_[std::size_t(next)], settings_.reachabilityFilter,
                                               endCos, endSin, params);
        root.arc = arc;
        root.target = first;
        root.cost = arc.length();
        root.rotation = alpha;
        ends.endCos = endCos;
        ends.endSin = endSin;
        return true;
    }

    void ChainGrowth::addChildrenFast(CandidateTree &tree, int node, int target, std::vector<int> &added,
                                      const std::array<double, 2> *first, std::size_t firstCount,
                                      TurnCache *cache, std::vector<ArcTurns::Turn *> *turnsAdded) const
    {
        // addChildren() without intermediate turns, step for step.
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        forEachStartArc(tree, node, [&](int on, const Arc &reachable, double upToCos, double upToSin,
                                        unsigned spinsBack) {
            std::array<double, 2> params{};
            ArcTurns *kept = nullptr;
            std::size_t count = 0;
            if (first != nullptr && on == node)
                params = *first, count = firstCount;
            else if (cache != nullptr)
            {
                // The arc's circle and the target decide the roots; the arc's cut only which of
                // them it holds: screenedTurningPointCandidates(), the same doubles.
                kept = cache->find(on, target);
                if (kept == nullptr)
                    kept = &cache->add(on, target, screenedCircleRoots(reachable, point, settings_.reachabilityFilter));
                count = candidatesOn(kept->roots, reachable.angle, upToCos, upToSin, params);
            }
            else
                count = screenedTurningPointCandidates(reachable, point, settings_.reachabilityFilter, upToCos,
                                                       upToSin, params);
            for (std::size_t k = 0; k < count; ++k)
            {
                ArcTurns::Turn scratch;
                ArcTurns::Turn &turn = turnAt(kept, reachable, params[k], point, scratch);
                if (!turn.found)
                    continue;
                if (const std::optional<CandidateTree::Node> child =
                        acceptedChild(tree, node, on, turn.tp, target, spinsBack))
                {
                    added.push_back(tree.add(*child, {turn.endCos, turn.endSin, turn.cosS, turn.sinS}));
                    if (turnsAdded != nullptr)
                        turnsAdded->push_back(&turn == &scratch ? nullptr : &turn);
                }
            }
        });
    }

    void ChainGrowth::lastArcs(const CandidateTree &tree, int node, int target, std::vector<LastArc> &out) const
    {
        // addChildrenFast() with only the cost computed.
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        const SearchLimits &limits = settings_.limits;
        forEachStartArc(tree, node, [&](int on, const Arc &reachable, double upToCos, double upToSin,
                                        unsigned spinsBack) {
            std::array<double, 2> params{};
            const std::size_t count = screenedTurningPointCandidates(reachable, point, settings_.reachabilityFilter,
                                                                     upToCos, upToSin, params);
            for (std::size_t k = 0; k < count; ++k)
            {
                double angle = 0.0, residual = 0.0;
                if (!turningAngleAt(reachable, params[k], point, angle, residual))
                    continue;
                const double cost = tree[node].cost + reachable.radius * angle;
                if (residual > limit::kTurningPointResidual * radius_ || !(angle > 0.0 && angle < kPi) ||
                    (limits.maxArcAngle && angle > *limits.maxArcAngle) || !withinLength(cost, limits))
                    continue;
                if (limits.maxZ)
                {
                    // The depth needs the arc itself: rare, so built here in full.
                    TurningPoint tp;
                    turningPointAt(reachable, params[k], point, tp);
                    if (!withinArcLimits(tp.next, limits))
                        continue;
                }
                LastArc arc;
                arc.cost = cost;
                arc.node = node;
                arc.on = on;
                arc.turnParam = params[k];
                arc.spins = tree[node].spins + spinsBack + 1;
                arc.pattern = tree[node].pattern && on == node;
                out.push_back(arc);
            }
        });
    }

    void ChainGrowth::completeSpins(CandidateTree &tree, int node) const
    {
        for (int n = node; n >= 0; n = tree[n].parent)
        {
            CandidateTree::Node &arc = tree[n];
            if (arc.branchFrom < 0 || arc.spin == arc.spin)
                continue;
            // The spin turningPointAt() gives there, the same double, from the arc that leaves.
            arc.spin = spinAt(tree[arc.branchFrom].arc, arc.turnParam, arc.arc);
        }
    }

    int ChainGrowth::addLastArc(CandidateTree &tree, LastArc &arc, int target) const
    {
        if (arc.added >= 0)
            return arc.added;
        TurningPoint tp;
        turningPointAt(tree[arc.on].arc, arc.turnParam, targets_[std::size_t(target)], tp);
        CandidateTree::Node child = nodeFrom(tree, arc.node, arc.on, tp, target);
        child.spins = arc.spins;
        child.pattern = arc.pattern;
        arc.added = tree.add(child);
        return arc.added;
    }

    void ChainGrowth::addLegsFromChannel(CandidateTree &tree, int node, int on, const Arc &reachable,
                                         unsigned spinsBack, int target, double ceiling, const NextTargetBound *rest,
                                         std::vector<int> &added) const
    {
        const unsigned turnsLeft = settings_.maxIntermediateTurns - 1;
        std::vector<Leg> legs;
        const LengthBudget budget = legBudget(tree, node, legs, ceiling);
        const double cost = node >= 0 ? tree[node].cost : 0.0;
        const WaypointScan &scan = waypointScan(reachable);
        const double r = reachable.radius;
        for (const PossibleAim &aim : scan.aims)
        {
            // The cuts need only where a leg would start and its heading there: first, before
            // acos and atan2, from the closed form's root directions (to round-off: with slack).
            bool mayPass = aim.directions < 0;
            for (int k = 0; k < aim.directions && !mayPass; ++k)
            {
                const auto [cosS, sinS] = aim.direction[std::size_t(k)];
                const Eigen::Vector3d start = reachable.center + r * (reachable.e1 * cosS + reachable.e2 * sinS);
                const Eigen::Vector3d heading = -reachable.e1 * sinS + reachable.e2 * cosS;
                mayPass = legMayPass(budget, rest, cost, ceiling, start, heading, target, kDirectionSlack);
            }
            if (!mayPass)
                continue;
            const Eigen::Vector3d &waypoint = settings_.waypoints[aim.waypoint];
            std::array<double, 2> params{};
            const std::size_t count =
                screenedTurningPointCandidates(reachable, waypoint, false, scan.endCos, scan.endSin, params);
            for (std::size_t k = 0; k < count; ++k)
            {
                // Then exactly, with turnAt's start and heading, from the same sine and cosine.
                const double cosS = std::cos(params[k]), sinS = std::sin(params[k]);
                const Eigen::Vector3d start = reachable.center + r * (reachable.e1 * cosS + reachable.e2 * sinS);
                const Eigen::Vector3d heading = -reachable.e1 * sinS + reachable.e2 * cosS;
                TurningPoint tp;
                if (!legMayPass(budget, rest, cost, ceiling, start, heading, target, 0.0) ||
                    !aimingTurnAt(reachable, params[k], cosS, sinS, waypoint, tp) ||
                    tp.residual > limit::kTurningPointResidual * radius_)
                    continue;
                Leg leg;
                leg.arc = extendedLeg(tp.next);
                leg.branchFrom = on;
                leg.turnParam = tp.s;
                leg.spinsBack = spinsBack;
                legs.assign(1, leg);
                addLegs(tree, node, legs, target, turnsLeft, ceiling, added);
            }
        }
    }

    bool ChainGrowth::legMayPass(const LengthBudget &budget, const NextTargetBound *rest, double cost,
                                 double ceiling, const Eigen::Vector3d &start, const Eigen::Vector3d &heading,
                                 int target, double slack) const
    {
        // The budget first (a few multiplications), then with the targets after this one, whose
        // bound moves by at most twice as much as the start.
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        const bool reachable = slack > 0.0 ? budget.mayReachNear(start, heading, point, slack * radius_, slack)
                                           : budget.mayReach(start, heading, point);
        return reachable && (rest == nullptr || !(cost + rest->from(start) * (1.0 - limit::kBoundSlack) >
                                                  ceiling + 2.0 * slack * radius_));
    }

    const ChainGrowth::WaypointScan &ChainGrowth::waypointScan(const Arc &reachable) const
    {
        // The same arcs come back for each next target of a node (and, in a tree of arcs, for
        // its children): their answers are kept for the last few arcs, found by their bits.
        static_assert(sizeof(Arc) == 11 * sizeof(double), "Arc compared by its bits");
        for (const WaypointScan &scan : scans_)
            if (std::memcmp(&scan.arc, &reachable, sizeof(Arc)) == 0)
                return scan;
        WaypointScan &scan = scans_[nextScan_];
        nextScan_ = (nextScan_ + 1) % scans_.size();
        scan.arc = reachable;
        scan.aims.clear();
        // Most waypoints have no turning point on the arc: the screen's tests for all waypoints
        // at once, in one loop, leave about one in eight.
        scan.endCos = std::cos(reachable.angle);
        scan.endSin = std::sin(reachable.angle);
        markPossibleTurns(reachable, scan.endCos, scan.endSin, waypointColumns_, possibleTurns_);
        for (std::size_t w = 0; w < settings_.waypoints.size(); ++w)
        {
            if (possibleTurns_[w] == 0)
                continue;
            PossibleAim aim{w, 0, {}};
            aim.directions =
                candidateDirections(reachable, settings_.waypoints[w], scan.endCos, scan.endSin, aim.direction);
            if (aim.directions != 0)
                scan.aims.push_back(aim);
        }
        return scan;
    }

    bool ChainGrowth::legProvablyAbove(const CandidateTree &tree, int node, const Arc &leg, int target,
                                       double ceiling) const
    {
        // The rest of the path leaves the leg along its heading: leastPathLength bounds it, and
        // the targets after this one add at least nothing.
        if (!settings_.curvatureBounds || !(ceiling < kNoCeiling))
            return false;
        // The length budget's test needs no trigonometry and makes four in five of these cuts.
        const Eigen::Vector3d &point = targets_[std::size_t(target)];
        if (!legBudget(tree, node, {}, ceiling).mayReachFrom(leg, point))
            return true;
        const double cost = node >= 0 ? tree[node].cost : 0.0;
        return cost + leastPathLength(leg, point, radius_) * (1.0 - limit::kBoundSlack) > ceiling;
    }

    LengthBudget ChainGrowth::legBudget(const CandidateTree &tree, int node, const std::vector<Leg> &legs,
                                        double ceiling) const
    {
        if (!settings_.curvatureBounds)
            return LengthBudget(kNoCeiling, radius_);
        double cost = node >= 0 ? tree[node].cost : 0.0;
        for (const Leg &leg : legs)
            cost += leg.arc.radius * leg.end;
        return LengthBudget((ceiling - cost) / (1.0 - limit::kBoundSlack), radius_);
    }

    std::optional<NextTargetBound> ChainGrowth::restBound(const CandidateTree &tree, int node, int target,
                                                         double ceiling) const
    {
        const unsigned after = node >= 0 ? allTargets() & ~tree.reachedMask(node) & ~(1u << unsigned(target)) : 0u;
        if (settings_.maxIntermediateTurns == 0 || !settings_.curvatureBounds || !(ceiling < kNoCeiling) || after == 0)
            return std::nullopt;
        channelArcs_.clear();
        if (settings_.treeOfArcs)
            tree.reachableArcs(node, channelArcs_);
        else
            channelArcs_.push_back(tree[node].arc);
        return NextTargetBound(channelArcs_, targets_, target, after);
    }

    bool ChainGrowth::mayReachWithin(const LengthBudget &budget, const Arc &leg, int target) const
    {
        return budget.mayReach(leg.start(), leg.e2, targets_[std::size_t(target)]);  // e2: the heading at the start
    }

    bool ChainGrowth::provablyAbove(const CandidateTree &tree, int node, double ceiling) const
    {
        if (!settings_.curvatureBounds || !(ceiling < kNoCeiling))
            return false;
        return tree[node].cost + curvatureAwareBound(tree, node) * (1.0 - limit::kBoundSlack) > ceiling;
    }

    bool ChainGrowth::isChainValid(CandidateTree &tree, int node) const
    {
        for (int n = node; n >= 0; n = tree[n].parent)
        {
            CandidateTree::Node &checked = tree[n];
            if (checked.valid < 0)
                checked.valid = validator_ == nullptr || isInsertionValid(checked) ? 1 : 0;
            if (checked.valid == 0)
                return false;
        }
        return true;
    }

    bool ChainGrowth::isInsertionValid(const CandidateTree::Node &node) const
    {
        if (node.straight == 0.0)
            return validator_->isArcValid(node.arc);
        const Eigen::Vector3d bend = node.arc.end();
        const Eigen::Vector3d end = bend + node.straight * node.arc.headingAt(node.arc.angle);
        return (node.arc.angle == 0.0 || validator_->isArcValid(node.arc)) && validator_->isSegmentValid(bend, end);
    }

    std::vector<Arc> ChainGrowth::startArcs(const CandidateTree &tree, int node) const
    {
        return settings_.treeOfArcs ? tree.reachableArcs(node) : std::vector<Arc>{tree[node].arc};
    }

    void ChainGrowth::startChannel(const CandidateTree &tree, int node, std::vector<Arc> &arcs,
                                   std::vector<Segment> &segments) const
    {
        if (settings_.treeOfArcs)
            return tree.reachableChannel(node, arcs, segments);
        const CsPath last = tree.insertionOf(node);
        arcs.push_back(last.arc);
        if (last.straight > 0.0)
            segments.push_back({last.arc.end(), last.end()});
    }

    double ChainGrowth::remainingBound(const CandidateTree &tree, int node) const
    {
        const unsigned remaining = allTargets() & ~tree.reachedMask(node);
        if (remaining == 0)
            return 0.0;
        channelArcs_.clear();
        channelSegments_.clear();
        if (bounded())
            startChannel(tree, node, channelArcs_, channelSegments_);
        else if (settings_.treeOfArcs)
            tree.reachableArcs(node, channelArcs_);
        else
            channelArcs_.push_back(tree[node].arc);
        return remainingDamageBound(channelArcs_, channelSegments_, targets_, remaining, targetDistances_.data());
    }

    double ChainGrowth::remainingBound(const CandidateTree &tree, int node, ArcTurns::Turn &turn) const
    {
        // The chain's channel is the turn's: its distances are worked out once, as needed.
        const unsigned remaining = allTargets() & ~tree.reachedMask(node);
        const unsigned missing = remaining & ~turn.distancesKnown;
        if (missing != 0)
        {
            channelArcs_.clear();
            if (settings_.treeOfArcs)
                tree.reachableArcs(node, channelArcs_);
            else
                channelArcs_.push_back(tree[node].arc);
            reachableSetDistances(channelArcs_, targets_, missing, turn.toChannel.data());
            turn.distancesKnown |= missing;
        }
        return remainingDamageBoundFromSetDistances(turn.toChannel.data(), targets_, remaining,
                                                    targetDistances_.data());
    }

    double ChainGrowth::curvatureAwareBound(const CandidateTree &tree, int node) const
    {
        const unsigned remaining = allTargets() & ~tree.reachedMask(node);
        if (remaining == 0)
            return 0.0;
        channelArcs_.clear();
        channelSegments_.clear();
        startChannel(tree, node, channelArcs_, channelSegments_);
        return curvatureAwareDamageBound(channelArcs_, channelSegments_, targets_, remaining, radius_,
                                         targetDistances_.data());
    }

    bool ChainGrowth::withinSpinLimit(const CandidateTree &tree, int node) const
    {
        return !settings_.limits.maxSpins || tree[node].spins <= *settings_.limits.maxSpins;
    }
}  // namespace needleplan::detail
