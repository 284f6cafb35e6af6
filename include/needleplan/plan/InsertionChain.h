#ifndef NEEDLEPLAN_PLAN_INSERTION_CHAIN_H
#define NEEDLEPLAN_PLAN_INSERTION_CHAIN_H

#include "needleplan/geometry/Arc.h"

#include <vector>

namespace needleplan
{
    /** \brief The paper's insertion pattern as geometry: arc k reaches the k-th target of the
        order; arc k+1 starts at the turning point s_k on arc k, after a spin.

        arcs[0] starts at the port; arcs[k+1] starts at arcs[k].pointAt(turnParams[k]) with the
        heading there, its bevel turned by spins[k]. */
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
