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
    };

    /** \brief Refines the port (x, y), kept inside the rectangle of \e ports, and the first-arc
        rotation of \e gridBest by cyclic coordinate descent, each step a Brent minimisation
        (Boost.Math brent_find_minima) over one grid step either side, the steps halving each
        round. The order is kept; the turning points stay exact for every trial. A trial is
        accepted only if it lowers the damage, so the result is never worse than the grid's. */
    Refinement refineChain(const MultiTargetSearch &search, const InsertionChain &gridBest, const PortGrid &ports,
                           unsigned rounds = 4);
}  // namespace needleplan

#endif
