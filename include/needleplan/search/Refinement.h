#ifndef NEEDLEPLAN_SEARCH_REFINEMENT_H
#define NEEDLEPLAN_SEARCH_REFINEMENT_H

#include "needleplan/plan/InsertionChain.h"
#include "needleplan/plan/PortGrid.h"
#include "needleplan/search/MultiTargetSearch.h"

namespace needleplan
{
    /** \brief A chain refined off the grid, and how far it moved. */
    struct Refinement
    {
        /** \brief The refined chain (the grid's own if nothing better was found). */
        InsertionChain chain;
        /** \brief Damage of the grid chain it started from. */
        double gridDamage{0.0};
        /** \brief Damage of the refined chain (never above gridDamage). */
        double refinedDamage{0.0};
        /** \brief Objective evaluations made. */
        unsigned evaluations{0};
        /** \brief Waypoints of the plan's intermediate turns that the last stage moved off their
            grid to lower the damage (0 without intermediate turns, or where it gained nothing). */
        unsigned movedWaypoints{0};
        /** \brief True if the bounded-curvature stage turned the first insertion's heading to lower
            the damage (refineEntryHeading). */
        bool headingRefined{false};
        /** \brief True if the certificate was computed (constant curvature, no template, no
            intermediate turns, RefinementSettings::certificateCells > 0). */
        bool certified{false};
        /** \brief The certificate (ContinuousBound.h): no plan of any order from any port of the
            rectangle at any rotation has less damage than this (if certified). */
        double lowerBound{0.0};
        /** \brief Cells the certificate's branch and bound bounded. */
        std::size_t boundCells{0};
        /** \brief True if the certificate closed the gap (lowerBound within 1e-9 of refinedDamage). */
        bool boundClosed{false};

        /** \brief How far above the continuous optimum the refined damage can be, in percent:
            100 (refinedDamage - lowerBound) / lowerBound (if certified; infinite if the bound is 0). */
        double gapPercent() const;
    };

    /** \brief How the grid's optimum is refined off the grid (refineGridOptimum). */
    struct RefinementSettings
    {
        /** \brief Starts per target order: its best grid cells (each with its best rotation). */
        unsigned startsPerOrder{3};
        /** \brief Objective evaluations per local solve. */
        unsigned evaluationsPerStart{400};
        /** \brief Fresh simplices from the best point so far, while they improve it. */
        unsigned restarts{8};
        /** \brief Points per axis of the lattice about the grid optimum (one grid step either side
            in x and y, one rotation step in the rotation) whose best point starts a polish; 0 or 1:
            none. */
        unsigned latticePoints{5};
        /** \brief The compass search's last step, in grid steps (and rotation steps). */
        double finestStep{1e-7};
        /** \brief Objective evaluations of each later stage: the waypoints that aim a plan's
            intermediate turns (refineWaypoints) and, with bounded curvature, the first
            insertion's heading (refineEntryHeading); 0: neither. */
        unsigned stageEvaluations{600};
        /** \brief Cell budget of the certificate (ContinuousBoundSettings::maxCells); 0: none. */
        std::size_t certificateCells{5000};
        /** \brief Worker threads for the starts (the result does not depend on it); 0: one per
            hardware thread. */
        unsigned threads{1};
    };

    /** \brief Refines the grid's optimum in every continuous variable of the plan: the port (x,
        y), kept inside the rectangle of \e ports, and the first-arc rotation. Each local solve
        is NLopt's subplex (SBPLX) on the damage of the best chain of its order at a trial (port,
        rotation), the turning points exact; a trial that is blocked or unreachable costs more
        than any plan, so no step lands on an invalid plan and the result always replays. The
        starts are the grid optimum after the cyclic coordinate descent of refineChain (so the
        result is never worse than it, nor than the grid), and the \e startsPerOrder best cells of
        each order's damage map, solved in parallel. A polish follows: a compass search that
        accepts only valid chains, from the best simplex result and from the best point of a
        small lattice about the grid optimum (RefinementSettings::latticePoints), which finds the
        optima on feasibility edges where the penalty's cliff stops the simplex. The best result
        wins, ties to the earlier start, so it is the same for every thread count. A plan with
        intermediate turns then has its waypoints refined too (refineWaypoints), and a
        bounded-curvature plan its first heading (refineEntryHeading). Last, where the
        model allows, the certificate (ContinuousBound.h): a lower bound on the damage over the
        whole port rectangle and rotation circle, every order. */
    Refinement refineGridOptimum(const MultiTargetSearch &search, const SearchResult &grid, const PortGrid &ports,
                                 const RefinementSettings &settings = {});

    /** \brief Refines \e refined.chain, a plan with intermediate turns found by \e search, in its
        waypoints as well: the port (x, y), the first-arc rotation and, on its plane, each
        waypoint that aims one of the plan's intermediate turns (a waypoint of the search's
        grid through which one of the plan's arcs before a turn passes). Each trial is the best
        chain of the plan's order at the trial's port and rotation when those moved waypoints
        are the only ones (the turning points exact, the validator and limits as in \e search);
        NLopt's subplex from the plan, restarted while it improves, within \e evaluations. Only
        a valid chain with less damage replaces the plan (movedWaypoints then counts the
        waypoints), so the result always replays and is never worse. Sequential and
        deterministic. Without intermediate turns in the plan, it returns \e refined as it is. */
    Refinement refineWaypoints(const MultiTargetSearch &search, const PortGrid &ports, Refinement refined,
                               unsigned evaluations);

    /** \brief Refines a bounded-curvature plan in its first insertion's heading too: the port (x,
        y) and the heading at the port, turned about two axes across it (within two rotation steps
        each). A trial is the best chain of the plan's order whose first insertion is the
        shortest (CS) path from the trial's heading (SearchSettings::entryHeading, the limits on
        the entry angle as in \e search). Subplex from the plan, restarted while it improves,
        within \e evaluations; only a valid chain with less damage replaces it (headingRefined).
        Returns \e refined as it is for the paper's model, or where the search has a template's
        fixed heading. */
    Refinement refineEntryHeading(const MultiTargetSearch &search, const PortGrid &ports, Refinement refined,
                                  unsigned evaluations);

    /** \brief The damage per order at each searched port, where the starts come from. */
    struct SearchedCells
    {
        /** \brief The ports, in the columns' order. */
        std::vector<Eigen::Vector3d> ports;
        /** \brief The orders, one per row. */
        std::vector<std::vector<int>> orders;
        /** \brief perOrder[o][i]: least damage of order o at ports[i] (+infinity: none). */
        std::vector<std::vector<double>> perOrder;
    };

    /** \brief refineGridOptimum from \e gridBest and the cells of a search whose ports are not in
        the grid's order (a PortSweep's, coarse to fine). */
    Refinement refineGridOptimum(const MultiTargetSearch &search, const InsertionChain &gridBest,
                                 const SearchedCells &cells, const PortGrid &ports,
                                 const RefinementSettings &settings = {});

    /** \brief Refines the port (x, y), kept inside the rectangle of \e ports, and the first-arc
        rotation of \e gridBest by cyclic coordinate descent, each step a Brent minimisation
        (Boost.Math brent_find_minima) over one grid step either side, the steps halving each
        round. The order is kept; the turning points stay exact for every trial. A trial is
        accepted only if it lowers the damage, so the result is never worse than the grid's. */
    Refinement refineChain(const MultiTargetSearch &search, const InsertionChain &gridBest, const PortGrid &ports,
                           unsigned rounds = 4);
}  // namespace needleplan

#endif
