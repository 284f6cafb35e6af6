#ifndef NEEDLEPLAN_SOLVER_PROBLEM_SOLVER_H
#define NEEDLEPLAN_SOLVER_PROBLEM_SOLVER_H

#include "needleplan/plan/Plan.h"
#include "needleplan/plan/Problem.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/plan/SolverFrame.h"
#include "needleplan/search/ContinuousBound.h"
#include "needleplan/search/IndependentInsertions.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/Refinement.h"
#include "needleplan/search/IntermediateWaypoints.h"
#include "needleplan/validity/ProblemArcValidator.h"
#include "needleplan/search/SearchSettingsFor.h"

#include <cstddef>
#include <functional>
#include <optional>

namespace needleplan
{
    /** \brief Everything a solve produces: the maps, the plan and the paper's baselines. The
        plans and the baselines' ports are in the problem's coordinates; the search (its maps,
        chains and port grid) in the problem's solver frame (SolverFrame.h), the same for the
        x/y/z form of ports. With several punctures (search.max_punctures, PunctureSplit.h) the
        three plans are those of the best split's punctures (Plan::puncturePlans), while the
        search and the baselines are those of every target in one puncture. */
    struct Solution
    {
        /** \brief The search over the port grid (with a tree of arcs when the problem allows it). */
        SearchResult search;
        /** \brief The optimal plan, or an infeasible one with a reason. */
        Plan plan;
        /** \brief The grid's best plan, before any refinement (the same as plan without it). */
        Plan gridPlan;
        /** \brief The best plan of the paper's pattern (each arc from the one before), for
            comparison; the same as plan when the problem has no tree of arcs, infeasible with a
            reason when only the tree has a plan. */
        Plan patternPlan;
        /** \brief One flexible insertion per target, each from its own best port. */
        IndependentInsertions flexibleBaseline;
        /** \brief One straight insertion per target, each from its own best port. */
        IndependentInsertions straightBaseline;
        /** \brief With search.refine, one puncture, constant curvature, no template and no
            intermediate turns: the refinement's certificate (ContinuousBound.h), a damage no plan
            from the port rectangle at any rotation goes below. Unset otherwise. */
        std::optional<ContinuousBound> certificate;
    };

    /** \brief Throws ProblemError, naming the field, if \e problem (built in code, not by the
        reader) is unusable: validateProblem() (ProblemValidation.h), the same checks and
        messages as the file reader's. solveProblem() calls it first. */
    inline void checkProblem(const Problem &problem)
    {
        validateProblem(problem);
    }

    /** \brief Solves \e problem with its own validity constraints (makeArcValidator()) and
        settings (searchSettingsFor()): the one entry point of the CLI. \e threads = 0 uses every
        hardware thread.

        \e progress is called with (ports searched, ports to search), one call at a time,
        possibly from worker threads. When the search finds no plan and the problem has clinical
        limits, explaining which limit binds searches more ports (solver/src/InfeasibilityReason.h): the
        total then grows to include them, so done == total is reported once, last, just before
        solveProblem() returns, and never before.

        With search.max_punctures > 1 and no single puncture for every target, the target
        subsets are searched one after another (each with \e threads), so the plan is the same
        for any thread count; their ports add to the progress's total as they start. */
    Solution solveProblem(const Problem &problem, unsigned threads = 1,
                          std::function<void(std::size_t, std::size_t)> progress = {});
}  // namespace needleplan

#endif
