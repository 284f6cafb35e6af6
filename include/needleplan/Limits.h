#ifndef NEEDLEPLAN_LIMITS_H
#define NEEDLEPLAN_LIMITS_H

#include <cstddef>

/** \file
    \brief Every limit, tolerance and default of needleplan in one place, each with the reason
    for its value. The problem validation (ProblemValidation.h), the file reader, the search, the
    solver and the OMPL planner read them from here; docs/format.md and the README quote them. */

namespace needleplan
{
    /** \brief Limits on a problem: what the validation accepts and the search can take. */
    namespace limit
    {
        // ---------------------------------------------------------------- targets

        /** \brief Most targets of a problem (the beam search's limit). The beam's time grows
            gently with n (about half a second at 12 targets on a 5 x 5 grid, docs/benchmarks.md), but its
            gap to the optimum grows too, and a chain's reached targets are kept as bits of an
            unsigned mask; 16 leaves both in a safe range. */
        constexpr std::size_t kMaxTargets = 16;
        /** \brief Most targets the exhaustive order search takes: it enumerates n! orders and
            keeps one damage map per order; 8! = 40320 maps, and 9! would be nine times more. */
        constexpr std::size_t kMaxExhaustiveTargets = 8;
        /** \brief Most targets branch and bound takes: it is exact, so its time grows four to
            eight times per target (about a minute at 10 targets on a 5 x 5 grid with 2 threads,
            docs/benchmarks.md, "The order search in n"). */
        constexpr std::size_t kMaxBranchAndBoundTargets = 10;
        /** \brief The automatic order search is exhaustive up to this many targets (without
            intermediate turns): there it is 2 to 4 times faster than branch and bound and gives
            one damage map per order; from 6 targets (720 orders) branch and bound takes over. */
        constexpr std::size_t kAutoExhaustiveTargets = 5;
        /** \brief The automatic order search is branch and bound up to this many targets, and the
            beam search beyond: exact in about 2 s at 8 targets, 13 s at 9 (docs/benchmarks.md,
            "The order search in n"), while the beam matched the optimum in every problem up to 7. */
        constexpr std::size_t kAutoBranchAndBoundTargets = 8;

        // ---------------------------------------------------------------- search sizes

        /** \brief Most channel states SequentialTargetsPlanner offers a later stage as starts
            (its tree_starts): beyond, a stage's start set is a typo's. */
        constexpr long long kMaxTreeStarts = 100000;
        /** \brief Most worker threads a caller may ask for (the CLI's --threads, the planner's
            threads): a port is a thread's unit of work, and beyond this many a typo is likelier
            than a machine. */
        constexpr long long kMaxThreads = 256;
        /** \brief Most ports of a grid (1000 x 1000): the damage maps hold a value per port
            and order, so memory, not the work budget, would bind beyond. */
        constexpr std::size_t kMaxPorts = 1000000;
        /** \brief Most first-arc rotations per port and order: 10^5 samples are 6e-5 rad apart,
            far finer than the refinement's off-grid search needs. */
        constexpr long long kMaxRotationSamples = 100000;
        /** \brief Widest beam: the beam holds this many partial chains per depth in memory,
            a thousand times the default. */
        constexpr long long kMaxBeamWidth = 1000000;
        /** \brief Most intermediate turns per target: each one multiplies the arcs tried by the
            number of waypoints (hundreds). */
        constexpr long long kMaxIntermediateTurns = 3;
        /** \brief Most waypoints per side of a waypoint plane (50 x 50 = 2500 per plane). */
        constexpr long long kMaxIntermediateGrid = 50;
        /** \brief Most first arcs per port and waypoint before an intermediate turn (a tenth of
            a degree apart). */
        constexpr long long kMaxIntermediateRotations = 3600;
        /** \brief Most skin punctures of a plan (search.max_punctures): one per target at most,
            and the exact split solves up to 2^n - 1 target subsets (docs/algorithms.md). */
        constexpr long long kMaxPunctures = 16;
        /** \brief Most waypoint planes (search.intermediate_depths): as many as targets. */
        constexpr std::size_t kMaxIntermediateDepths = 16;
        /** \brief The work budget: most first arcs one search may try (target orders, or target
            pairs without the exhaustive search, x ports x rotations), and as many arcs towards
            waypoints with intermediate turns: beyond it a typo in a grid size is the likelier
            cause than a wish. It counts first arcs, not time: what grows from each (the order
            search's nodes, a wide beam, bounded curvature's scans, intermediate turns beyond the
            first) can make a problem within it take many minutes. */
        constexpr double kMaxFirstArcs = 2e9;

        // ---------------------------------------------------------------- sizes and numbers

        /** \brief Largest magnitude of any length or coordinate: keeps R^4 and |T - C|^4 of the
            turning-point quartic finite in a double (1e12^4 = 1e48, far below 1e308). */
        constexpr double kMaxMagnitude = 1e12;
        /** \brief Largest coordinate of a target or a port, in R: a double there still resolves
            the plans' tolerances (its spacing 2e-11 R, against the 1e-9 R a plan reaches a target
            to); farther out a translated problem loses its plan to round-off. */
        constexpr double kMaxOffsetInRadii = 1e5;
        /** \brief Smallest needle radius: keeps the tolerances relative to R (down to 1e-12 R)
            above the double's resolution near 1 (2e-16). */
        constexpr double kMinRadius = 1e-9;
        /** \brief Most obstacles: each one is checked against every arc of the search. */
        constexpr std::size_t kMaxObstacles = 100000;
        /** \brief Largest clinical limit on an angle, degrees: a forward or entry angle beyond
            a half turn is no limit at all. */
        constexpr double kMaxLimitAngleDeg = 180.0;
        /** \brief Largest point number in targets.points (a markups file's points, from 1). */
        constexpr long long kMaxMarkupsPoint = 1000000;
        /** \brief Largest limits.max_spins: a plan of 16 targets with 3 intermediate turns each
            has 63 spins plus its spins back, far fewer. */
        constexpr long long kMaxSpinsLimit = 1000;

        // ---------------------------------------------------------------- tolerances (x R)

        /** \brief Two targets closer than this times R are one target: the replay reaches a
            target to kReachTolerance R, so two such targets cannot be told apart. */
        constexpr double kCoincidenceTolerance = 1e-9;
        /** \brief A path reaches a target if it passes within this times R (the OMPL goal, the
            state space's connection test and the tests' replay): ten times the turning-point
            residual, so the round-off of replaying a chain arc by arc fits in it. */
        constexpr double kReachTolerance = 1e-9;
        /** \brief A turning point is offered only if its arc misses its target by at most this
            times R: near a double root the closed form loses digits, and a tenth of the reach
            tolerance leaves room for the replay's own round-off. */
        constexpr double kTurningPointResidual = 1e-10;
        /** \brief Branch and bound shaves each lower bound on the damage still to come by this
            fraction (relative): the bound is trusted only to round-off, so a branch whose best
            completion ties the incumbent in exact arithmetic is never cut by a rounding error. */
        constexpr double kBoundSlack = 1e-9;
        /** \brief Branch and bound drops a chain for one met before in the same state only if
            that one is cheaper by more than this times the best damage so far (relative): their
            completions add the same arcs, and this margin, far above the round-off of adding a
            few hundred of them, keeps every dropped completion strictly dearer, never a tie. */
        constexpr double kStateMergeMargin = 1e-12;
        /** \brief A point within this times R of the skin plane, the tissue box or an obstacle
            counts as on it (the exact arc checks, a port on the tissue's boundary, a target on a
            shell's triangle): the round-off of a point
            computed on an arc of radius R, a few thousand units in the last place. */
        constexpr double kBoundaryTolerance = 1e-12;
        /** \brief A template's axes u and v (ports.u, ports.v) count as orthogonal if the cosine
            of their angle is at most this (relative, not times R): a direction typed to nine
            digits, or computed, is orthogonal to that accuracy; the reader then makes it exact. */
        constexpr double kOrthogonalityTolerance = 1e-9;
        /** \brief The default collision tolerance (search.collision_tolerance), times R: an arc
            is refused wrongly only within a thousandth of R of an obstacle, far below clinical
            accuracy, with a few dozen capsules per arc. */
        constexpr double kDefaultCollisionTolerance = 1e-3;
        /** \brief The smallest collision tolerance, times R: the chords per arc grow as the
            inverse square root of the tolerance (2s <= tolerance, s the sagitta), so 1e-6 R
            already means about 30 times the default's capsules. */
        constexpr double kMinCollisionTolerance = 1e-6;
        /** \brief The largest collision tolerance, times R: beyond R / 10 an arc could be
            refused for an obstacle more than a tenth of its radius away. */
        constexpr double kMaxCollisionTolerance = 0.1;
    }  // namespace limit

    /** \brief Defaults of the search settings, shared by SearchSettings, Problem (so by the file
        format, whose optional fields default to Problem's) and the OMPL planner's parameters. */
    namespace defaults
    {
        /** \brief N12, first arcs per port and order: the paper's Table I value. */
        constexpr unsigned kRotationSamples = 271;
        /** \brief The reachability-torus pre-filter is on: it never changes a result, only saves time. */
        constexpr bool kReachabilityFilter = true;
        /** \brief Later arcs may start on any arc the needle can retract to (never worse than
            the paper's pattern, which is solved beside it). */
        constexpr bool kTreeOfArcs = true;
        /** \brief Partial chains the beam keeps per depth: at this width the beam matched the
            exact optimum in every scaling problem up to 7 targets (docs/benchmarks.md, "The order search in n"). */
        constexpr unsigned kBeamWidth = 1024;
        /** \brief No intermediate turns: the paper's single arcs. */
        constexpr unsigned kIntermediateTurns = 0;
        /** \brief Waypoints per side of a waypoint plane (49 per plane). */
        constexpr unsigned kIntermediateGrid = 7;
        /** \brief First arcs per port and waypoint before an intermediate turn (15 degrees apart). */
        constexpr unsigned kIntermediateRotations = 24;
        /** \brief One skin puncture: the paper's plan (several only when asked for). */
        constexpr unsigned kMaxPunctures = 1;
        /** \brief No off-grid refinement: the grid's plan is what the damage maps show. */
        constexpr bool kRefine = false;
    }  // namespace defaults
}  // namespace needleplan

#endif
