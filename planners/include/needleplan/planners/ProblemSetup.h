#ifndef NEEDLEPLAN_PLANNERS_PROBLEM_SETUP_H
#define NEEDLEPLAN_PLANNERS_PROBLEM_SETUP_H

#include "needleplan/plan/Problem.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/ProblemDefinition.h>

#include <memory>

namespace needleplan
{
    /** \brief A NeedleStateSpace for \e problem: its radius, duty-cycled steering for bounded
        curvature (needle.steering), and as bounds its tissue box, or, without one, the box of its
        ports and targets grown by 2R (every arc of the search stays within 2R of a port or a
        turning point). */
    std::shared_ptr<NeedleStateSpace> makeNeedleStateSpace(const Problem &problem);

    /** \brief Validates \e problem (validateProblem(): ProblemError naming the field, as the
        file reader and solveProblem() raise it), then gives \e pdef a MultiTargetGoal with the
        targets of \e problem (reached to limit::kReachTolerance R) and sets the planner's port
        region and every search setting through searchSettingsFor(), the CLI's own translation
        (rotation samples, pre-filter, tree of arcs, order search, beam width, intermediate
        turns and their waypoints, clinical limits), and the off-grid refinement. Validity comes
        from the SpaceInformation the planner was made with: with an ArcMotionValidator over
        makeArcValidator(\e problem) (which also carries min_clearance, the needle's diameter
        and the collision tolerance) the planner then plans what solveProblem() plans.

        Both functions pose the problem in its solver frame (inSolverFrame(), SolverFrame.h): the
        skin is the plane z = ports.z and the tissue lies towards +z. For the x/y/z form of ports
        that is the problem's own frame; for a template (ports.origin, u, v) the space's states
        are in the template's frame, and problem.portFrame maps them to the problem's
        coordinates (inProblemFrame() does it for a Plan).

        An OMPL path is one motion from one port, so the planner plans one puncture:
        search.max_punctures is not used (solveProblem() plans several). */
    void applyProblem(const Problem &problem, ompl::base::ProblemDefinition &pdef,
                      MultiTargetInsertionPlanner &planner);
}  // namespace needleplan

#endif
