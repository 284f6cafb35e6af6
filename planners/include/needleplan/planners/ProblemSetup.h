#ifndef NEEDLEPLAN_PLANNERS_PROBLEM_SETUP_H
#define NEEDLEPLAN_PLANNERS_PROBLEM_SETUP_H

#include "needleplan/plan/Problem.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/ProblemDefinition.h>

#include <memory>

namespace needleplan
{
    /** \brief A NeedleStateSpace for \e problem: its radius, and as bounds its tissue box, or,
        without one, the box of its ports and targets grown by 2R (every arc of the search stays
        within 2R of a port or a turning point). */
    std::shared_ptr<NeedleStateSpace> makeNeedleStateSpace(const Problem &problem);

    /** \brief Gives \e pdef a MultiTargetGoal with the targets of \e problem and sets the
        planner's port region, rotation samples, pre-filter and tree-of-arcs option from it:
        the planner then searches what solveProblem() searches (validity comes from the
        SpaceInformation the planner was made with). */
    void applyProblem(const Problem &problem, ompl::base::ProblemDefinition &pdef, MultiTargetInsertionPlanner &planner);
}  // namespace needleplan

#endif
