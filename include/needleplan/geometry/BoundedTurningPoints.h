#ifndef NEEDLEPLAN_GEOMETRY_BOUNDED_TURNING_POINTS_H
#define NEEDLEPLAN_GEOMETRY_BOUNDED_TURNING_POINTS_H

#include "needleplan/geometry/CsPath.h"

#include <Eigen/Core>
#include <functional>
#include <type_traits>
#include <vector>

namespace needleplan
{
    /** \brief Where on an inserted channel to turn towards a target with bounded curvature.

        The damage of the next insertion from the point at parameter u of \e insertion (an arc of
        radius R, then a straight segment; CsPath's parameter) is L(u), the length of the
        shortest CS path from the tip frame there (shortestCsLength). Returns, in increasing u
        over [0, \e upTo], every local minimum of L and every point where L leaves the reachable
        set (the torus boundary, where the CS path is a single arc of radius R: the paper's
        turning points, so that bounded curvature offers every plan of the paper's model).

        On the straight segment L is unimodal on each reachable interval (dL/ds = -cos phi,
        phi the CS arc's sweep, which grows along the segment): its minimum is in closed form.
        On the arc dL/ds = -(cos phi + cos sigma (1 - cos phi)), sigma the spin towards the
        target (docs/geometry.md): its sign is scanned every pi/16 and each change from + to -
        is solved by Boost's TOMS 748. */
    std::vector<double> boundedTurningPoints(const CsPath &insertion, double upTo, const Eigen::Vector3d &target);

    /** \brief boundedTurningPoints() under limits on the next insertion: \e excess measures how
        far a CS path breaks them (the path keeps to them where it is <= 0; continuous along the
        channel). Where the limits refuse one of the points above, also every point where the
        allowed paths end while L still falls towards the refused ones, or begin while L grows
        away from them, so that the least L over the allowed points of each piece is among the
        candidates (the local minima of L over the set the limits leave). Those ends are found by
        scanning every pi/16 and at the points above, and solving each change on the excess by
        Boost's TOMS 748 to 1e-12; each is on the allowed side of the change. A stretch wholly
        between two refused scan points is found where the scanned excess has a refused local
        minimum, by minimising the excess between its neighbours (Brent); one narrower than
        that minimum's basin can still be missed. */
    template <typename Excess>
    std::vector<double> boundedTurningPoints(const CsPath &insertion, double upTo, const Eigen::Vector3d &target,
                                             const Excess &excess);

    /** \brief boundedTurningPoints() under limits, for an \e excess of any callable type. */
    std::vector<double> boundedTurningPointsUnder(const CsPath &insertion, double upTo, const Eigen::Vector3d &target,
                                                  const std::function<double(const CsPath &)> &excess);

    template <typename Excess>
    std::vector<double> boundedTurningPoints(const CsPath &insertion, double upTo, const Eigen::Vector3d &target,
                                             const Excess &excess)
    {
        // A predicate (true: allowed) would be taken for an excess of 1 (refused) without this.
        static_assert(std::is_same_v<std::invoke_result_t<const Excess &, const CsPath &>, double>,
                      "excess returns how far a path breaks the limits (a double, <= 0 where it keeps to them)");
        return boundedTurningPointsUnder(insertion, upTo, target, excess);
    }

    /** \brief dL/ds at parameter \e u of \e insertion (s = arc length along it), in closed form;
        NaN where the target is not reachable by a CS path from there. Exposed for tests. */
    double boundedTurningSlope(const CsPath &insertion, double u, const Eigen::Vector3d &target);
}  // namespace needleplan

#endif
