#ifndef NEEDLEPLAN_SEARCH_SEARCH_SETTINGS_H
#define NEEDLEPLAN_SEARCH_SEARCH_SETTINGS_H

#include "needleplan/Limits.h"
#include "needleplan/geometry/Steering.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace needleplan
{
    /** \brief Limits the search enforces on every chain, in the search's own terms (the
        solver derives them from a problem's ClinicalLimits). Unset means no limit. */
    struct SearchLimits
    {
        /** \brief Largest forward angle of any arc, radians. */
        std::optional<double> maxArcAngle;
        /** \brief Least z component of the unit heading at the port (cosine of the entry angle). */
        std::optional<double> minEntryHeadingZ;
        /** \brief Largest z any point of the path may reach. */
        std::optional<double> maxZ;
        /** \brief Largest total inserted length. */
        std::optional<double> maxLength;
        /** \brief Most spins in the plan (spins back included). */
        std::optional<unsigned> maxSpins;
    };

    /** \brief How the search chooses the order in which the targets are reached. */
    enum class OrderSearch
    {
        /** Every order on its own (n! orders), which gives one damage map per order. */
        Exhaustive,
        /** Exact: depth-first over orders and arcs together, pruned by a lower bound on the
            damage still to come (RemainingDamageBound); seeded by the beam search. */
        BranchAndBound,
        /** Heuristic: a beam search over partial chains ranked by damage plus that bound, then
            a local improvement of the order (moves and swaps of targets). */
        Beam
    };

    /** \brief The order search for \e targets targets: \e requested if set, else automatic:
        exhaustive up to 5 targets (limit::kAutoExhaustiveTargets; it also gives one damage map
        per order and is the fastest there) unless intermediate turns are allowed, branch and
        bound up to 8 (limit::kAutoBranchAndBoundTargets), the beam search beyond. With
        intermediate turns each target has hundreds of ways in, and only branch and bound's
        pruning keeps that tractable. */
    inline OrderSearch orderSearchFor(std::size_t targets, std::optional<OrderSearch> requested = std::nullopt,
                                      unsigned intermediateTurns = 0)
    {
        if (requested)
            return *requested;
        if (targets <= limit::kAutoExhaustiveTargets && intermediateTurns == 0)
            return OrderSearch::Exhaustive;
        return targets <= limit::kAutoBranchAndBoundTargets ? OrderSearch::BranchAndBound : OrderSearch::Beam;
    }

    /** \brief "exhaustive", "branch_and_bound" or "beam", as in problem files. */
    inline const char *orderSearchName(OrderSearch search)
    {
        switch (search)
        {
            case OrderSearch::Exhaustive:
                return "exhaustive";
            case OrderSearch::BranchAndBound:
                return "branch_and_bound";
            case OrderSearch::Beam:
                break;
        }
        return "beam";
    }

    /** \brief Settings of the multi-target search (Algorithm 1 of the paper). The defaults are
        those of Limits.h (namespace defaults), shared with Problem, the file format and the OMPL
        planner, except treeOfArcs. */
    struct SearchSettings
    {
        /** \brief How each insertion bends: the paper's arcs of radius R, or with bounded
            curvature the shortest path of curvature <= 1/R to its target (CsPath.h), which
            makes the first insertion straight and the turning point a continuous choice. */
        Steering steering{Steering::ConstantCurvature};
        /** \brief A needle-guide template: the first insertion's unit heading at every port (into
            the tissue); unset leaves it free. The first insertion is then the CS path from it
            with bounded curvature, and with constant curvature only an arc of radius R that
            happens to reach the first target from it (almost none do). */
        std::optional<Eigen::Vector3d> entryHeading;
        /** \brief N12: first arcs per port and order, at alpha_k = 2 pi k / N. */
        unsigned rotationSamples{defaults::kRotationSamples};
        /** \brief Reject turning-point searches the reachability tori rule out (never changes a result). */
        bool reachabilityFilter{defaults::kReachabilityFilter};
        /** \brief Cut branches by the curvature-aware bounds (curvatureAwareDamageBound,
            leastPathLength, LengthBudget): in branch and bound, and through waypoints against the
            best so far or the pattern's best. It never changes a result; off only to measure what
            it saves. */
        bool curvatureBounds{true};
        /** \brief Enumerate the chains with the streamlined kernels: the sines and cosines of
            the rotations and of each turning point computed once, turning points ruled out
            before their inverse trigonometry where both roots lie off the arc, and the last
            arc of each chain costed before it is built (only the chains that could win are).
            The same results, bit for bit; false runs the plain enumeration, the reference the
            tests and map_benchmark compare against. Used with constant curvature, no template
            heading and no intermediate turns (by the beam search and branch and bound too, to
            grow their chains); elsewhere the plain enumeration runs. */
        bool fastEnumeration{true};
        /** \brief With the fast enumeration, on orders of up to five targets: bound each first
            arc's chains from below first (without inverse trigonometry, ChainCostBound), then
            enumerate the rotations in order of that floor, only until the first valid chain in
            rank order costs less than every floor left. The same results, bit for bit; off only
            to measure what it saves. */
        bool rotationFloors{true};
        /** \brief Branch and bound on problems of at least this many targets, where the checks
            are closed forms (ArcValidator::isCheap()): a valid partial chain's state (its
            reached targets and the arcs it can retract to) is kept, and a later chain met in a
            state at a higher damage is not grown, since each of its completions costs more than
            the same completion of the first. The same results, bit for bit (a state is known by
            a 128-bit hash, ChainStates.h). Below 10 targets it cost about what it saved
            (docs/benchmarks.md); 0 merges always. */
        std::size_t mergeStatesFrom{10};
        /** \brief Let each later arc start on any arc the needle can retract to (a tree of
            arcs), not only on the arc just inserted (the paper's pattern). */
        bool treeOfArcs{defaults::kTreeOfArcs};
        /** \brief Also find the best chain of the paper's pattern (SearchResult::bestPattern),
            from the same enumeration. */
        bool alsoPattern{false};
        /** \brief How the target order is searched, as resolved (orderSearchFor(): a problem's
            automatic choice is exhaustive for the few targets a default search is given). */
        OrderSearch orderSearch{OrderSearch::Exhaustive};
        /** \brief Partial chains the beam search keeps per depth (branch and bound runs the beam too
            where chains tie for the least damage: the beam's is then the answer if it is one). */
        unsigned beamWidth{defaults::kBeamWidth};
        /** \brief Intermediate turns allowed per target (0: the paper's single arcs): a target may
            be reached by up to this many more arcs, each joined to the next by a spin where it
            ends, without retraction (the paper's section 5.3). */
        unsigned maxIntermediateTurns{defaults::kIntermediateTurns};
        /** \brief The points that aim the arcs before an intermediate turn: each such arc is one
            that would reach a waypoint (from a turning point on the channel, or from the port);
            it is cut where one spin and one arc reach the target (or the next waypoint). */
        std::vector<Eigen::Vector3d> waypoints;
        /** \brief First arcs per port and waypoint before an intermediate turn, at 2 pi k / N. */
        unsigned intermediateRotations{defaults::kIntermediateRotations};
        /** \brief Clinical limits on every chain. */
        SearchLimits limits;
        /** \brief Worker threads for the port map; 0 means one per hardware thread. */
        unsigned threads{1};
        /** \brief Called with (ports done, ports in all) as the map fills; may be called from
            worker threads, one call at a time. */
        std::function<void(std::size_t, std::size_t)> progress;
    };
}  // namespace needleplan

#endif
