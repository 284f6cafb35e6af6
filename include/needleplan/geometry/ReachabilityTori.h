#ifndef NEEDLEPLAN_GEOMETRY_REACHABILITY_TORI_H
#define NEEDLEPLAN_GEOMETRY_REACHABILITY_TORI_H

#include "needleplan/geometry/Arc.h"
#include <Eigen/Core>

namespace needleplan
{
    /** \brief The torus function of the paper's Eq. (14), f = (Rmj - sqrt(x'^2 + y'^2))^2 + z'^2 - Rmn^2,
        for a torus centred at \e centre with symmetry axis \e axis (unit); negative inside.
        The local frame is built from the axis alone (no division by a coordinate). */
    double torusFunction(const Eigen::Vector3d &p, const Eigen::Vector3d &centre, const Eigen::Vector3d &axis,
                         double majorRadius, double minorRadius);

    /** \brief The reachability pre-filter of the paper's section 4: a necessary condition for a
        turning point on \e arc to reach \e target with one new arc of forward angle below pi.

        Every such new arc stays within 2R of its turning point, so the target must lie inside
        the spindle torus about the arc's circle (major radius R, minor 2R) and, where its
        nearest circle point falls outside the arc, inside the ball of radius 2R about the
        nearer end (which holds the paper's horn torus there). The test can only reject targets
        that have no turning point, so it never changes a search result. */
    bool mayReach(const Arc &arc, const Eigen::Vector3d &target);
}  // namespace needleplan

#endif
