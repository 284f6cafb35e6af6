#ifndef NEEDLEPLAN_SEARCH_PROBLEM_SOLVER_H
#define NEEDLEPLAN_SEARCH_PROBLEM_SOLVER_H

#include "needleplan/plan/Plan.h"
#include "needleplan/plan/Problem.h"
#include "needleplan/search/IndependentInsertions.h"
#include "needleplan/search/MultiTargetSearch.h"

#include <cstddef>
#include <functional>

namespace needleplan
{
    /** \brief Everything a solve produces: the maps, the plan and the paper's baselines. */
    struct Solution
    {
        /** \brief The search over the port grid. */
        SearchResult search;
        /** \brief The optimal plan, or an infeasible one with a reason. */
        Plan plan;
        /** \brief One flexible insertion per target, each from its own best port. */
        IndependentInsertions flexibleBaseline;
        /** \brief One straight insertion per target, each from its own best port. */
        IndependentInsertions straightBaseline;
    };

    /** \brief Solves \e problem with its own validity constraints (skin, tissue box, spheres):
        the one entry point the CLI and the OMPL planner share. \e threads = 0 uses every
        hardware thread; \e progress is as in SearchSettings. */
    Solution solveProblem(const Problem &problem, unsigned threads = 1,
                          std::function<void(std::size_t, std::size_t)> progress = {});

    /** \brief The search settings a problem asks for. */
    SearchSettings settingsFor(const Problem &problem, unsigned threads);
}  // namespace needleplan

#endif
