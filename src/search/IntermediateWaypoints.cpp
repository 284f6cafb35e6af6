#include "needleplan/search/IntermediateWaypoints.h"

#include "needleplan/plan/ObstacleAt.h"

#include <algorithm>
#include <limits>

namespace needleplan
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** The waypoint planes' depths: the problem's, or one through each obstacle's centre,
            or half way down to the shallowest target. */
        std::vector<double> waypointDepths(const Problem &problem)
        {
            std::vector<double> depths = problem.intermediateDepths;
            if (!depths.empty())
                return depths;
            for (const Sphere &s : problem.spheres)
                depths.push_back(s.center.z());
            for (const AlignedBox &b : problem.boxes)
                depths.push_back(0.5 * (b.min.z() + b.max.z()));
            for (const MeshObstacle &m : problem.meshes)
            {
                double low = kInfinity, high = -kInfinity;
                for (const Eigen::Vector3d &v : m.mesh.vertices)
                {
                    low = std::min(low, v.z());
                    high = std::max(high, v.z());
                }
                depths.push_back(0.5 * (low + high));
            }
            std::sort(depths.begin(), depths.end());
            depths.erase(std::unique(depths.begin(), depths.end()), depths.end());
            if (depths.empty())
            {
                double shallowest = kInfinity;
                for (const Eigen::Vector3d &t : problem.targets)
                    shallowest = std::min(shallowest, t.z());
                depths.push_back(0.5 * (problem.ports.z + shallowest));
            }
            return depths;
        }
    }  // namespace

    std::vector<Eigen::Vector3d> intermediateWaypoints(const Problem &problem)
    {
        const std::vector<double> depths = waypointDepths(problem);
        // The rectangle of the ports and targets, grown by a quarter of its size.
        Eigen::Vector2d low(problem.ports.xMin, problem.ports.yMin), high(problem.ports.xMax, problem.ports.yMax);
        for (const Eigen::Vector3d &t : problem.targets)
        {
            low = low.cwiseMin(t.head<2>());
            high = high.cwiseMax(t.head<2>());
        }
        const Eigen::Vector2d margin = 0.25 * (high - low);
        low -= margin;
        high += margin;
        if (problem.tissue)
        {
            low = low.cwiseMax(problem.tissue->min.head<2>());
            high = high.cwiseMin(problem.tissue->max.head<2>());
        }
        const PortGrid plane{
            low.x(), high.x(), low.y(), high.y(), 0.0, problem.intermediateGrid, problem.intermediateGrid};
        std::vector<Eigen::Vector3d> waypoints;
        for (double depth : depths)
            for (std::size_t i = 0; i < plane.size(); ++i)
            {
                Eigen::Vector3d w = plane.port(i);
                w.z() = depth;
                if (obstacleAt(problem, w).empty())
                    waypoints.push_back(w);
            }
        return waypoints;
    }
}  // namespace needleplan
