#include "needleplan/planners/ProblemSetup.h"

#include "needleplan/planners/MultiTargetGoal.h"

namespace needleplan
{
    std::shared_ptr<NeedleStateSpace> makeNeedleStateSpace(const Problem &problem)
    {
        AlignedBox box;
        if (problem.tissue)
            box = *problem.tissue;
        else
        {
            const PortGrid &g = problem.ports;
            box.min = Eigen::Vector3d(g.xMin, g.yMin, g.z);
            box.max = Eigen::Vector3d(g.xMax, g.yMax, g.z);
            for (const Eigen::Vector3d &t : problem.targets)
            {
                box.min = box.min.cwiseMin(t);
                box.max = box.max.cwiseMax(t);
            }
            box.min.array() -= 2.0 * problem.radius;
            box.max.array() += 2.0 * problem.radius;
        }
        auto space = std::make_shared<NeedleStateSpace>(problem.radius);
        ompl::base::RealVectorBounds bounds(3);
        for (unsigned i = 0; i < 3; ++i)
        {
            bounds.setLow(i, box.min[i]);
            bounds.setHigh(i, box.max[i]);
        }
        space->setBounds(bounds);
        return space;
    }

    void applyProblem(const Problem &problem, ompl::base::ProblemDefinition &pdef, MultiTargetInsertionPlanner &planner)
    {
        pdef.setGoal(std::make_shared<MultiTargetGoal>(pdef.getSpaceInformation(), problem.targets, 1e-9 * problem.radius));
        planner.setPortRegion(problem.ports);
        planner.setRotationSamples(problem.rotationSamples);
        planner.setReachabilityFilter(problem.reachabilityFilter);
        planner.setTreeOfArcs(problem.treeOfArcs);
    }
}  // namespace needleplan
