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

        Every such new arc stays within 2R of its turning point, which lies on the arc's circle,
        so the target must lie inside the spindle torus about that circle (major radius R, minor
        2R; the paper's f of Eq. (14) about n1). The paper's horn tori at the arc's ends would
        cut the set further; they are not used, since against the exact closed-form solver,
        whose own screen is as cheap, even this torus gains nothing (docs/benchmarks.md,
        "Measured speed"). The test only rejects targets that have no turning point, so it never
        changes a search result. */
    bool mayReach(const Arc &arc, const Eigen::Vector3d &target);
}  // namespace needleplan

#endif
