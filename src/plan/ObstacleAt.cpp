#include "needleplan/plan/ObstacleAt.h"

#include "FieldChecks.h"
#include "needleplan/Limits.h"

namespace needleplan
{
    namespace
    {
        /** "the <kind> obstacle "name"", or \e unnamed for an obstacle without a name. */
        std::string described(const char *kind, const ObstacleTraits &traits, const std::string &unnamed)
        {
            return traits.name.empty() ? unnamed
                                       : std::string("the ") + kind + " obstacle " + detail::quoted(traits.name);
        }

        /** Whether a mesh obstacle holds \e point grown by \e margin. A solid without a
            clearance is asked for its inside only, as ever (the waypoints of existing problems
            stay where they were); a clearance or a shell asks for the distance to its triangles. */
        bool meshHolds(const MeshObstacle &m, const Eigen::Vector3d &point, double margin)
        {
            const bool solid = m.surface == MeshSurface::Solid;
            if (solid && m.mesh.contains(point))
                return true;
            return (!solid || m.traits.clearance > 0.0) && m.mesh.distanceTo(point) <= margin;
        }
    }  // namespace

    std::string obstacleAt(const Problem &problem, const Eigen::Vector3d &point)
    {
        for (std::size_t i = 0; i < problem.spheres.size(); ++i)
        {
            const Sphere &s = problem.spheres[i];
            const ObstacleTraits &traits = traitsAt(problem.sphereTraits, i);
            if ((point - s.center).norm() <= s.radius + obstacleMargin(problem, traits, 0.0))
                return described("sphere", traits, "a sphere obstacle");
        }
        for (std::size_t i = 0; i < problem.boxes.size(); ++i)
        {
            const ObstacleTraits &traits = traitsAt(problem.boxTraits, i);
            if (problem.boxes[i].contains(point, obstacleMargin(problem, traits, 0.0)))
                return described("box", traits, "a box obstacle");
        }
        for (const MeshObstacle &m : problem.meshes)
            if (meshHolds(m, point, obstacleMargin(problem, m.traits, 0.0)))
                return described("mesh", m.traits, "the mesh obstacle " + m.file) +
                       (m.traits.name.empty() ? "" : " (" + m.file + ")");
        if (problem.tissue && !problem.tissue->contains(point, limit::kBoundaryTolerance * problem.radius))
            return "the outside of the tissue box";
        return "";
    }
}  // namespace needleplan
