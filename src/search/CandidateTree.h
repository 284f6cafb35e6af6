#ifndef NEEDLEPLAN_SRC_SEARCH_CANDIDATE_TREE_H
#define NEEDLEPLAN_SRC_SEARCH_CANDIDATE_TREE_H

// Internal to the search: the chains every order search builds, and the rules by which a chain
// may grow. Not installed.

#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/LengthBudget.h"
#include "needleplan/geometry/Shapes.h"
#include "needleplan/geometry/TurningPoint.h"
#include "needleplan/plan/InsertionChain.h"
#include "needleplan/search/ArcValidator.h"
#include "needleplan/search/NextTargetBound.h"
#include "needleplan/search/SearchSettings.h"

#include "TurnCache.h"

#include "../geometry/TurningPointCandidates.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace needleplan::detail
{
    /** Partial and complete chains as a tree of arcs: node k's arc starts at a turning point on
        an arc of its parent's chain (or at the port, for a root). */
    struct CandidateTree
    {
        static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
        struct Node
        {
            Arc arc;
            double straight{0.0};   // bounded curvature: the straight piece after the arc
            int target{-1};         // the target this arc reaches
            int parent{-1};         // the node of the arc inserted before this one
            int branchFrom{-1};     // the node of the arc this one starts on
            double turnParam{0.0};  // on that arc
            double spin{0.0};       // at that turning point
            double cost{0.0};       // inserted length from the port to this arc's end
            double rotation{0.0};   // of the root's first arc
            unsigned spins{0};      // spin steps of the plan up to this arc, spins back included
            unsigned reached{0};    // the targets the chain up to this arc has reached (add() sets it)
            bool pattern{true};     // every arc so far starts on the arc before it
            signed char valid{-1};  // -1 not checked yet, 0 blocked, 1 allowed
        };
        std::vector<Node> nodes;
        /** The fast enumeration's screen of a node's turning points: the cosine and sine of its
            arc's angle and of its turnParam (NaN where unknown). */
        struct Ends
        {
            double endCos{kUnknown}, endSin{kUnknown}, turnCos{kUnknown}, turnSin{kUnknown};
        };
        /** ends[n] for the nodes the fast enumeration added (a side table, so that the plain
            enumeration's nodes stay as they were); may be shorter than nodes. */
        std::vector<Ends> ends;

        int add(Node node)
        {
            node.reached = (node.parent >= 0 ? nodes[std::size_t(node.parent)].reached : 0u) |
                           (node.target >= 0 ? 1u << unsigned(node.target) : 0u);
            nodes.push_back(std::move(node));
            return int(nodes.size()) - 1;
        }
        int add(Node node, const Ends &end)
        {
            ends.resize(nodes.size());
            ends.push_back(end);
            return add(std::move(node));
        }
        Ends endsOf(int n) const
        {
            return std::size_t(n) < ends.size() ? ends[std::size_t(n)] : Ends{};
        }
        /** Keeps the first \e size nodes. */
        void truncate(std::size_t size)
        {
            nodes.resize(size);
            ends.resize(std::min(ends.size(), size));
        }
        /** Keeps, of the nodes from \e from on, only \e kept (nothing may refer to the others),
            renumbered in that order from \e from; \e kept is set to their new numbers. */
        void keepOnly(std::size_t from, std::vector<int> &kept);
        /** Appends a copy of nodes [\e from, \e to), whose links point below \e from or within
            that range, with the links within it moved along to the copies; returns how far the
            copies lie from the originals. */
        int appendCopy(std::size_t from, std::size_t to);
        const Node &operator[](int n) const
        {
            return nodes[std::size_t(n)];
        }
        Node &operator[](int n)
        {
            return nodes[std::size_t(n)];
        }
        /** The arcs a next arc may start on, from the end of \e node's arc back to the port: the
            whole last arc, then each arc it grew from, up to its branch point. */
        std::vector<Arc> reachableArcs(int node) const;
        /** reachableArcs(), appended to \e arcs. */
        void reachableArcs(int node, std::vector<Arc> &arcs) const;
        /** reachableArcs() and, with bounded curvature, the straight pieces of those insertions. */
        void reachableChannel(int node, std::vector<Arc> &arcs, std::vector<Segment> &segments) const;
        /** Node \e n's insertion: its arc, then its straight piece. */
        CsPath insertionOf(int n) const
        {
            return CsPath{true, 0.0, (*this)[n].arc, (*this)[n].straight};
        }
        /** The targets the chain ending at \e node has reached, as a bit mask. */
        unsigned reachedMask(int node) const
        {
            return (*this)[node].reached;
        }
        /** The order of the chain ending at \e node. */
        std::vector<int> orderOf(int node) const;
        /** The chain ending at \e node as an InsertionChain, one record per node of its path. */
        InsertionChain chainOf(int node, const Eigen::Vector3d &port) const;
    };

    /** The growth rules every order search shares: which first arcs a port offers and which arcs
        continue a chain, under the settings' clinical limits and the tree or pattern rule. One
        search on one thread uses it (the bounds keep working space in it). */
    class ChainGrowth
    {
    public:
        ChainGrowth(double radius, const std::vector<Eigen::Vector3d> &targets, const ArcValidator *validator,
                    const SearchSettings &settings);

        /** Adds to \e tree the first arcs from \e port to target \e first at \e rotations (the
            FirstArcFamily convention fixed by target \e second, or none if \e second < 0) and
            appends their nodes to \e added. */
        void addRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                      const std::vector<double> &rotations, std::vector<int> &added) const;
        /** addRoots()' first part: the roots of its family of first arcs (and the straight
            root of bounded curvature or a template's heading). */
        void addFamilyRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                            const std::vector<double> &rotations, std::vector<int> &added) const;
        /** addRoots()' second part, which does not depend on \e second: with intermediate turns,
            the first insertions to target \e first through waypoints. */
        void addAimedRoots(CandidateTree &tree, const Eigen::Vector3d &port, int first,
                           std::vector<int> &added) const;
        /** Adds to \e tree every arc from the chain ending at \e node to \e target and appends
            their nodes to \e added, in the order of the arcs retracted to, then increasing s.
            Paths through waypoints that provably cost more than \e ceiling are left out. With
            bounded curvature, \e cache (a depth-first search's, or null) keeps the paths found
            from each cut of an insertion for the chains below that retract to it. */
        void addChildren(CandidateTree &tree, int node, int target, std::vector<int> &added,
                         double ceiling = std::numeric_limits<double>::infinity(), TurnCache *cache = nullptr) const;
        /** True if every chain through \e node provably costs more than \e ceiling (its damage
            plus curvatureAwareBound, shaved by the round-off slack). */
        bool provablyAbove(const CandidateTree &tree, int node, double ceiling) const;
        /** True if every arc of the chain ending at \e node is allowed by the validator; each
            arc is checked once per tree and the answer kept on its node. */
        bool isChainValid(CandidateTree &tree, int node) const;
        /** True if checking a chain costs no more than closed forms (ArcValidator::isCheap()). */
        bool checksAreCheap() const
        {
            return validator_ == nullptr || validator_->isCheap();
        }
        /** The arcs a next arc of the chain ending at \e node may start on: the reachable arcs
            in a tree of arcs, the last arc alone in the paper's pattern. */
        std::vector<Arc> startArcs(const CandidateTree &tree, int node) const;
        /** True if the search plans with bounded curvature (every insertion a CS path). */
        bool bounded() const
        {
            return settings_.steering == Steering::BoundedCurvature;
        }
        /** remainingDamageBound for the targets the chain ending at \e node has not reached. */
        double remainingBound(const CandidateTree &tree, int node) const;
        /** The same for a chain whose last arc leaves at \e turn (addChildrenFast()'s), from the
            distances kept there, the same double; those missing are computed and kept. */
        double remainingBound(const CandidateTree &tree, int node, ArcTurns::Turn &turn) const;
        /** curvatureAwareDamageBound for the same targets: tighter, and dearer to compute. */
        double curvatureAwareBound(const CandidateTree &tree, int node) const;
        /** True if the chain ending at \e node keeps to the spin limit. */
        bool withinSpinLimit(const CandidateTree &tree, int node) const;

        /** True if the streamlined enumeration (SearchSettings::fastEnumeration) applies:
            constant curvature, no template heading, no intermediate turns. */
        bool hasFastEnumeration() const
        {
            return !bounded() && !settings_.entryHeading && settings_.maxIntermediateTurns == 0;
        }
        /** True if addRoots() may add \e arc as a first arc (the limits on its entry and length). */
        bool isAllowedFirstArc(const Arc &arc) const;
        /** addRoots()' first arc of \e family at the rotation with cosine \e cosAlpha and sine
            \e sinAlpha, if addRoots() would add it, and its turning points for target \e next
            (at most two, in \e params; their number in \e count). \e endCos, \e endSin: the
            cosine and sine of the family's arc angle. */
        bool familyRoot(const FirstArcFamily &family, int first, double alpha, double cosAlpha, double sinAlpha,
                        double endCos, double endSin, int next, CandidateTree::Node &root, CandidateTree::Ends &ends,
                        std::array<double, 2> &params, std::size_t &count) const;
        /** addChildren() for hasFastEnumeration(): the same nodes in the same order, bit for bit,
            with the turning points screened before their inverse trigonometry and each point's
            sine and cosine computed once. With \e first, the turning points on the node's own
            arc are those given (\e firstCount of them), as familyRoot() found them. With \e cache
            (a depth-first search's, for \e tree), what it finds on each arc towards \e target is
            kept there, and found there again; \e turnsAdded then gets, for each node added, the
            turn kept for it (null if none). */
        void addChildrenFast(CandidateTree &tree, int node, int target, std::vector<int> &added,
                             const std::array<double, 2> *first = nullptr, std::size_t firstCount = 0,
                             TurnCache *cache = nullptr, std::vector<ArcTurns::Turn *> *turnsAdded = nullptr) const;

        /** Gives the arcs of the chain ending at \e node that were built without their spin
            (only a chain that wins needs it) the spin at their turning point, before chainOf(). */
        void completeSpins(CandidateTree &tree, int node) const;

        /** A chain's last arc known by its cost alone: what addChildren() would add, without
            the arc's frame and spin, which only the chains that could win need. */
        struct LastArc
        {
            double cost{0.0};  // of the whole chain, exactly as addChildren() computes it
            int node{-1};      // the chain the arc continues
            int on{-1};        // the node of the arc it starts on
            double turnParam{0.0};
            unsigned spins{0};
            bool pattern{true};
            int added{-1};  // its node once addLastArc() has built it
        };
        /** The arcs addChildren(tree, node, target) would add, in the same order and with the
            same costs, appended to \e out without building them (hasFastEnumeration() only). */
        void lastArcs(const CandidateTree &tree, int node, int target, std::vector<LastArc> &out) const;
        /** Adds \e arc (from lastArcs() for \e target) to \e tree as addChildren() would have
            (the same node, bit for bit), once, and returns its node. */
        int addLastArc(CandidateTree &tree, LastArc &arc, int target) const;

        double radius() const
        {
            return radius_;
        }
        const std::vector<Eigen::Vector3d> &targets() const
        {
            return targets_;
        }
        const SearchSettings &settings() const
        {
            return settings_;
        }

    private:
        /** One arc of a path with intermediate turns, before it is cut where the next one starts. */
        struct Leg
        {
            Arc arc;                // on its forward half circle
            int branchFrom{-1};     // the first leg: the channel arc it starts on (-1 at the port)
            double turnParam{0.0};  // where it starts on the arc before
            unsigned spinsBack{0};  // the first leg: spins back to reach its start
            double rotation{0.0};   // a leg from the port: its rotation
            double end{0.0};        // where the next leg starts on it
        };
        /** Calls visit(on, reachable, cos, sin, spinsBack) for each arc a next arc of the chain
            ending at \e node may start on, cut where the needle can retract to along it: the
            last arc whole, then (with a tree of arcs) each arc it grew from up to its branch
            point; cos and sin are the fast enumeration's cosine and sine of that cut (NaN where
            unknown), spinsBack the spins back to reach it. */
        template <typename Visit>
        void forEachStartArc(const CandidateTree &tree, int node, Visit visit) const
        {
            int on = node;
            unsigned spinsBack = 0;
            double upTo = tree[node].arc.angle;
            double upToCos = tree.endsOf(node).endCos, upToSin = tree.endsOf(node).endSin;
            while (on >= 0)
            {
                Arc reachable = tree[on].arc;
                reachable.angle = upTo;
                visit(on, reachable, upToCos, upToSin, spinsBack);
                if (!settings_.treeOfArcs)
                    break;
                upTo = tree[on].turnParam;
                upToCos = tree.endsOf(on).turnCos;
                upToSin = tree.endsOf(on).turnSin;
                on = tree[on].branchFrom;
                ++spinsBack;
            }
        }
        /** The child of \e node that leaves arc \e on at \e tp to \e target (\e spinsBack spins
            back to reach it), or nothing if its arc misses the target to round-off or breaks a limit. */
        std::optional<CandidateTree::Node> acceptedChild(const CandidateTree &tree, int node, int on,
                                                         const TurningPoint &tp, int target, unsigned spinsBack) const;
        static Arc extendedLeg(Arc arc);
        /** Every target's bit. */
        unsigned allTargets() const
        {
            return targets_.size() >= 32 ? ~0u : (1u << unsigned(targets_.size())) - 1u;
        }
        /** The channel a next insertion of the chain ending at \e node may start on, straight
            pieces apart (startArcs' rule). */
        void startChannel(const CandidateTree &tree, int node, std::vector<Arc> &arcs,
                          std::vector<Segment> &segments) const;
        /** Bounded curvature: the straight insertion to \e first, or the CS path from the
            heading of the entry cone closest to it; with a template, the CS path from its heading. */
        void addStraightRoot(CandidateTree &tree, const Eigen::Vector3d &port, int first, int second,
                             std::vector<int> &added) const;
        /** The insertion's heading at the port: towards \e direction, or the nearest heading the
            entry-angle limit allows. */
        Eigen::Vector3d coneHeading(const Eigen::Vector3d &direction) const;
        /** Bounded curvature: the CS paths to \e target from every local minimum of their
            length, and every torus-boundary point, on the channel the needle can retract to. */
        void addBoundedChildren(CandidateTree &tree, int node, int target, std::vector<int> &added,
                                TurnCache *cache) const;
        /** addBoundedChildren()'s paths from node \e on's insertion cut at \e upTo: (u, the CS
            path from there) in increasing u, for those within the limits on any one insertion;
            from \e cache if it holds them, else found (and kept there, if given). */
        const std::vector<std::pair<double, CsPath>> &boundedPathsFrom(const CandidateTree &tree, int on, double upTo,
                                                                      int target, TurnCache *cache) const;
        /** boundedTurningPoints() on \e channel cut at \e upTo, with the ends of the stretches
            the limits on one insertion allow where such limits are set. */
        std::vector<double> turningPointsWithinLimits(const CsPath &channel, double upTo,
                                                      const Eigen::Vector3d &target) const;
        /** True if an insertion (arc, then \e straight) keeps to the limits on any one insertion. */
        bool withinInsertionLimits(const Arc &arc, double straight) const;
        /** How far that insertion breaks those limits: the largest of its arc angle less the
            limit and its deepest z less the limit; it keeps to them where this is <= 0 (-inf
            without limits, NaN where a part is). */
        double insertionLimitExcess(const Arc &arc, double straight) const;
        /** The validator's answer on a node's arc and straight piece. */
        bool isInsertionValid(const CandidateTree::Node &node) const;
        /** A turn an intermediate turn may take towards a target: isUsableAim() and a forward angle. */
        bool isUsableTurn(const TurningPoint &tp) const;
        /** A turn towards a waypoint (screenedAimingTurns()) an intermediate turn may take: within
            the residual, and not at the leg's very start. */
        bool isUsableAim(const TurningPoint &tp) const;
        /** A waypoint an arc may turn towards (markPossibleTurns), with its closed form's root
            directions (candidateDirections: \e directions of them, or -1 if unknown). */
        struct PossibleAim
        {
            std::size_t waypoint;
            int directions;
            std::array<std::array<double, 2>, 2> direction;
        };
        /** The waypoints \e reachable may turn towards, in turn, as the paths through waypoints
            try them: a path is cut by where it would start before its turn is found. */
        /** False if no path that leaves the arc at \e start, along \e heading, and reaches
            \e target passes the cuts: the leg's budget and NextTargetBound \e rest (if any),
            for a start and heading known to within \e slack (in R) of the leg's own. */
        bool legMayPass(const LengthBudget &budget, const NextTargetBound *rest, double cost, double ceiling,
                        const Eigen::Vector3d &start, const Eigen::Vector3d &heading, int target,
                        double slack) const;
        /** Paths to \e target that leave the channel at \e reachable towards a waypoint. */
        void addLegsFromChannel(CandidateTree &tree, int node, int on, const Arc &reachable, unsigned spinsBack,
                                int target, double ceiling, const NextTargetBound *rest,
                                std::vector<int> &added) const;
        /** The bound on the damage after the chain ending at \e node when its next insertion
            reaches \e target and more targets remain, for the cut on legs above \e ceiling
            (none without SearchSettings::curvatureBounds, a ceiling or such targets). */
        std::optional<NextTargetBound> restBound(const CandidateTree &tree, int node, int target,
                                                 double ceiling) const;
        /** Ends the path of \e legs at \e target, or turns towards another waypoint. */
        void addLegs(CandidateTree &tree, int node, std::vector<Leg> &legs, int target, unsigned turnsLeft,
                     double ceiling, std::vector<int> &added) const;
        /** True if every path that runs along \e leg after the chain ending at \e node and then
            on to \e target provably costs more than \e ceiling. */
        bool legProvablyAbove(const CandidateTree &tree, int node, const Arc &leg, int target, double ceiling) const;
        /** The length a path may still take after the chain ending at \e node and \e legs (cut at
            their turns) without costing more than \e ceiling, shaved to round-off (unlimited
            without SearchSettings::curvatureBounds). */
        LengthBudget legBudget(const CandidateTree &tree, int node, const std::vector<Leg> &legs, double ceiling) const;
        /** False if no path that runs along \e leg from its start and on to \e target fits in
            \e budget: the cut on a leg before its closed-form turning points are found. It takes
            a few multiplications and cuts about three in four of the legs from the channel, where
            leastPathLength() would cost more than the root finding it saves. */
        bool mayReachWithin(const LengthBudget &budget, const Arc &leg, int target) const;
        /** The damage of the chain ending at \e node followed by \e legs, cut at their turns, and
            the arc from the last one at \e last: the cost commitLegs() gives the new child. */
        static double pathCost(const CandidateTree &tree, int node, const std::vector<Leg> &legs,
                               const TurningPoint &last);
        /** Adds the legs cut at their turns and the arc from the last one to \e target. */
        void commitLegs(CandidateTree &tree, int node, const std::vector<Leg> &legs, const TurningPoint &last,
                        int target, std::vector<int> &added) const;

        double radius_;
        const std::vector<Eigen::Vector3d> &targets_;
        const ArcValidator *validator_;
        const SearchSettings &settings_;
        // The bounds' working space, kept between calls so that they allocate nothing: a
        // ChainGrowth belongs to one search on one thread.
        std::vector<double> targetDistances_;  // |t_i - t_j|, row-major: the bounds' spanning trees
        mutable std::vector<Arc> channelArcs_;
        mutable std::vector<Segment> channelSegments_;
        mutable std::vector<std::pair<double, CsPath>> boundedPaths_;  // boundedPathsFrom()'s, without a cache
        /** The waypoints an arc may turn towards, in turn, as the paths through waypoints try
            them, with the cosine and sine of its angle: a path is cut by where it would start
            before its turn is found. */
        struct WaypointScan
        {
            Arc arc{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.0};
            double endCos{0.0}, endSin{0.0};
            std::vector<PossibleAim> aims;
        };
        /** The scan of \e reachable, kept or made. */
        const WaypointScan &waypointScan(const Arc &reachable) const;
        /** The waypoints as coordinate arrays, and which of them an arc may turn to (waypointScan). */
        PointColumns waypointColumns_;
        mutable std::vector<std::uint64_t> possibleTurns_;
        /** waypointScan's last answers (a ring): more than the arcs a node's children start on. */
        mutable std::array<WaypointScan, 16> scans_;
        mutable std::size_t nextScan_{0};
    };
}  // namespace needleplan::detail

#endif
