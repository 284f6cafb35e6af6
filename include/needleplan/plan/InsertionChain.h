#ifndef NEEDLEPLAN_PLAN_INSERTION_CHAIN_H
#define NEEDLEPLAN_PLAN_INSERTION_CHAIN_H

#include "needleplan/geometry/Arc.h"

#include <vector>

namespace needleplan
{
    /** \brief An insertion as geometry, a tree of arcs: arc k reaches the k-th target of the
        order (or, with intermediate turns, the target targetOf(k)); arc k+1 starts at a turning point on an arc already inserted, after a spin.

        arcs[0] starts at the port. arcs[k+1] starts at arcs[j].pointAt(turnParams[k]), with the
        heading there and the bevel turned by spins[k], where j = parent(k + 1). In the paper's
        pattern j = k (parents empty); in a tree of arcs j is arc k or one of the arcs it grew
        from, and the turning point lies before the point where that arc's next arc branches
        off, so the needle reaches it by retracting along its channel (spinning back past each
        spin on the way). */
    struct InsertionChain
    {
        /** \brief The port, exactly as given (arcs[0].start() carries round-off). */
        Eigen::Vector3d port{Eigen::Vector3d::Zero()};
        /** \brief Target indices (from 0) in the order reached. */
        std::vector<int> order;
        /** \brief One arc per target. */
        std::vector<Arc> arcs;
        /** \brief Turning point parameter on arcs[k] for arcs[k+1]. */
        std::vector<double> turnParams;
        /** \brief Signed spin (radians) at each turning point. */
        std::vector<double> spins;
        /** \brief Rotation alpha (radians) of the first arc about the port-target chord. */
        double rotation{0.0};
        /** \brief parents[k]: the arc that arc k starts on (parents[0] = -1); empty for the
            paper's pattern, where it is k - 1. */
        std::vector<int> parents;

        /** \brief reaches[k]: the target (index from 0) arc k ends on, or -1 for an arc that ends
            at an intermediate turn (the next arc starts at its end, after a spin, without a
            retraction); empty when every arc reaches a target, arcs[k] reaching order[k]. */
        std::vector<int> reaches;
        /** \brief The target arc \e k ends on, or -1 at an intermediate turn. */
        int targetOf(std::size_t k) const
        {
            return reaches.empty() ? order[k] : reaches[k];
        }
        /** \brief Number of intermediate turns: arcs that end on no target. */
        std::size_t intermediateTurns() const
        {
            std::size_t count = 0;
            for (int target : reaches)
                count += target < 0 ? 1 : 0;
            return count;
        }
        /** \brief The arc that arc \e k (>= 1) starts on. */
        int parent(std::size_t k) const
        {
            return parents.empty() ? int(k) - 1 : parents[k];
        }
        /** \brief True if some arc starts on an arc other than the one before it. */
        bool isTree() const
        {
            for (std::size_t k = 1; k < parents.size(); ++k)
                if (parents[k] != int(k) - 1)
                    return true;
            return false;
        }

        /** \brief Tissue damage: the total length inserted. */
        double damage() const
        {
            double sum = 0.0;
            for (const Arc &arc : arcs)
                sum += arc.length();
            return sum;
        }
    };
}  // namespace needleplan

#endif
