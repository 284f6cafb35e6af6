#ifndef NEEDLEPLAN_SRC_SEARCH_CHAIN_COST_BOUND_H
#define NEEDLEPLAN_SRC_SEARCH_CHAIN_COST_BOUND_H

// Internal to the search: a lower bound on the cost of every chain the fast enumeration grows
// from one first arc, found without inverse trigonometry. Not installed.

#include "needleplan/geometry/Arc.h"

#include <Eigen/Core>
#include <vector>

namespace needleplan::detail
{
    /** The least cost any chain grown from one first arc may have, and the least a chain of
        the paper's pattern may have (+infinity where there is none). */
    struct ChainCostFloor
    {
        double any;
        double pattern;
    };

    /** Lower bounds on the chains' costs, from the closed form of the turning points alone.
        Both turning points of an arc towards a target lie at the same distance D from it,
        D^2 = K - 2 R rho cos(u) with the closed form's K, rho and cos(u); the arc from either
        to the target is 2 R asin(D / 2R) long. The later arcs' frames come from the roots'
        directions by products and square roots. Every quantity is shaved by far more than its
        round-off, and a chain whose frame is ill-conditioned (a double root, a target almost
        on the heading line) is bounded by its cost so far: the floor is never above the
        cost of a chain the enumeration builds (ChainCostBoundTest). */
    class ChainCostBound
    {
    public:
        /** The floor is sharp (within ~1e-5 of the best chain, ChainCostBoundTest) on orders of
            up to this many targets. Deeper, the frames built from rough roots lose digits: the
            floor is looser, and chains whose frames cannot be trusted at all are bounded by
            their cost so far. */
        static constexpr std::size_t kSharpTargets = 3;
        /** Orders of up to this many targets are worth a floor (measured: 1.3x on four targets,
            1.0x to 1.2x on five); on longer ones it would cost more than it saves. */
        static constexpr std::size_t kFlooredTargets = 5;

        /** \e treeOfArcs as SearchSettings::treeOfArcs: later arcs may start on earlier arcs. */
        ChainCostBound(double radius, const std::vector<Eigen::Vector3d> &targets, bool treeOfArcs);

        /** The floor on the chains that start with \e first (to order[0]; \e endCos and
            \e endSin: the cosine and sine of its angle) and reach the rest of \e order in turn.
            Branches that cost at least \e cutoff (any, and in the pattern) are bounded by what
            they cost at least, not explored: only a floor below it is sharp. */
        ChainCostFloor floorFrom(const Arc &first, double endCos, double endSin, const std::vector<int> &order,
                                 const ChainCostFloor &cutoff) const;

    private:
        struct RoughArc;
        struct ClosedForm;
        struct Roots;
        /** Bounds the chains that continue, at cost \e cost so far, from the arcs reach[0,
            reachCount) (the last inserted first) to order[depth] and on; the next depth's arcs
            are laid out after them. */
        void descend(RoughArc *reach, std::size_t reachCount, const std::vector<int> &order, std::size_t depth,
                     double cost, bool pattern, const ChainCostFloor &cutoff, ChainCostFloor &floor) const;
        ClosedForm closedFormOn(const RoughArc &arc, const Eigen::Vector3d &target) const;
        Roots rootsOn(const RoughArc &arc, const ClosedForm &form) const;
        bool childFrom(const RoughArc &arc, double cosS, double sinS, double directionError,
                       const Eigen::Vector3d &target, RoughArc &child, bool &backward) const;

        double radius_;
        double halfInverseRadius_;  // 1 / 2R
        const std::vector<Eigen::Vector3d> &targets_;
        bool treeOfArcs_;
    };
}  // namespace needleplan::detail

#endif
