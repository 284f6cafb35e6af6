#include "needleplan/search/RemainingDamageBound.h"

#include <algorithm>
#include <limits>

namespace needleplan
{
    namespace
    {
        double distanceToSet(const std::vector<Arc> &arcs, const std::vector<Segment> &segments,
                             const Eigen::Vector3d &p)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const Arc &arc : arcs)
                nearest = std::min(nearest, arc.distanceTo(p));
            for (const Segment &segment : segments)
                nearest = std::min(nearest, segment.distanceTo(p));
            return nearest;
        }

        /** Prim's algorithm over the targets and one more vertex, the reachable set, whose
            distance to target i is toSet[i]. */
        double spanningTreeLength(const std::vector<Eigen::Vector3d> &targets, const std::vector<double> &toSet)
        {
            // Start the tree at the set: each target's attachment cost is its distance to it.
            std::vector<double> attach = toSet;
            std::vector<bool> inTree(targets.size(), false);
            double length = 0.0;
            for (std::size_t added = 0; added < targets.size(); ++added)
            {
                std::size_t next = targets.size();
                for (std::size_t i = 0; i < targets.size(); ++i)
                    if (!inTree[i] && (next == targets.size() || attach[i] < attach[next]))
                        next = i;
                inTree[next] = true;
                length += attach[next];
                for (std::size_t i = 0; i < targets.size(); ++i)
                    if (!inTree[i])
                        attach[i] = std::min(attach[i], (targets[i] - targets[next]).norm());
            }
            return length;
        }
    }  // namespace

    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Eigen::Vector3d> &remaining)
    {
        return remainingDamageBound(reachable, {}, remaining);
    }

    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                const std::vector<Eigen::Vector3d> &remaining)
    {
        if (remaining.empty())
            return 0.0;
        if (reachable.empty() && straight.empty())
            return std::numeric_limits<double>::infinity();
        std::vector<double> toSet(remaining.size());
        for (std::size_t i = 0; i < remaining.size(); ++i)
            toSet[i] = distanceToSet(reachable, straight, remaining[i]);
        return remainingDamageBoundFromDistances(toSet, remaining);
    }

    double remainingDamageBoundFromDistances(const std::vector<double> &toSet,
                                             const std::vector<Eigen::Vector3d> &remaining)
    {
        if (remaining.empty())
            return 0.0;
        const double farthest = *std::max_element(toSet.begin(), toSet.end());
        return std::max(farthest, 0.5 * spanningTreeLength(remaining, toSet));
    }
}  // namespace needleplan
