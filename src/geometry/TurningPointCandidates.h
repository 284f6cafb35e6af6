#ifndef NEEDLEPLAN_SRC_GEOMETRY_TURNING_POINT_CANDIDATES_H
#define NEEDLEPLAN_SRC_GEOMETRY_TURNING_POINT_CANDIDATES_H

// Internal to the library: the root finding of findTurningPoints() without building the
// turning points, for searches that need only some of them. Not installed.

#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/TurningPoint.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace needleplan::detail
{
    /** The parameters s, in increasing order, at which findTurningPoints(arc, target)
        evaluates turningPointAt() (at most two; it keeps those where turningPointAt succeeds).
        Returns how many were written to \e s. */
    std::size_t turningPointCandidates(const Arc &arc, const Eigen::Vector3d &target, std::array<double, 2> &s);

    /** turningPointCandidates(), the same doubles, for searches that try many arcs in vain and
        take only forward turns: none when \e filter and mayReach(arc, target) is false; not the
        one whose new arc surely has a forward angle of pi or more (the closed form's root where
        the target lies behind the heading, beyond round-off); and none, found without acos or
        atan2, when the roots left lie clearly off the arc. \e endCos and \e endSin are the
        cosine and sine of arc.angle, or NaN if the caller does not have them (then only the
        roots on the circle's far half are ruled out). */
    std::size_t screenedTurningPointCandidates(const Arc &arc, const Eigen::Vector3d &target, bool filter,
                                               double endCos, double endSin, std::array<double, 2> &s);

    /** The directions (cos s, sin s) of the closed form's roots for \e target that the screen
        of screenedTurningPointCandidates() (without the filter, \e endCos and \e endSin as
        there) keeps, found without acos or atan2: each of its candidates s lies within 1e-9 of
        one of them. Returns how many (0 to 2), or -1 where they are not known so (an arc beyond
        half a turn, the target on the arc's own circle, within 1e-6 of a double root), for
        cuts that need only where on the arc a turn could be. */
    int candidateDirections(const Arc &arc, const Eigen::Vector3d &target, double endCos, double endSin,
                            std::array<std::array<double, 2>, 2> &directions);

    /** Points as three coordinate arrays, for markPossibleTurns(). */
    struct PointColumns
    {
        std::vector<double> x, y, z;
    };

    /** Sets \e possible[i] to 0 where screenedTurningPointCandidates(arc, point i, false,
        \e endCos, \e endSin) surely finds nothing, by its own tests with wider margins (the
        closed form's clear miss |A0| > 1.01 |B0|, and roots clearly off the arc or backward),
        to 1 elsewhere: those tests for every point in one loop without branches. */
    void markPossibleTurns(const Arc &arc, double endCos, double endSin, const PointColumns &points,
                           std::vector<std::uint64_t> &possible);

    /** findTurningPoints(arc, target), the same turning points but those that surely turn
        backward, from screenedTurningPointCandidates() without the reachability filter: for the
        waypoints, which most arcs miss. Their spins are NaN: spinAt() gives each one's, for the
        few a search keeps. */
    TurningPoints screenedTurningPointsWithoutSpin(const Arc &arc, const Eigen::Vector3d &target, double endCos,
                                                   double endSin);

    /** screenedTurningPointsWithoutSpin(arc, point, endCos, endSin) for arcs that only aim at
        \e point (a waypoint): only the turning points whose new arc reaches it turning forward
        by an angle in (0, pi), each the same but for next.angle, which is not computed (NaN):
        saves an atan2 each. */
    TurningPoints screenedAimingTurns(const Arc &arc, const Eigen::Vector3d &point, double endCos, double endSin);

    /** screenedAimingTurns()' turning point at its candidate \e s (screenedTurningPointCandidates'
        without the filter) from \e cosS = std::cos(s) and \e sinS = std::sin(s): the same
        TurningPoint, or false where it gives none, for searches that first look at the arc's
        point and heading there. */
    bool aimingTurnAt(const Arc &arc, double s, double cosS, double sinS, const Eigen::Vector3d &point,
                      TurningPoint &out);

    /** findTurningPoints(arc, target), the same turning points but those that surely turn
        backward (as screenedTurningPointCandidates() leaves them out): every one a search can
        take, since its arcs after the first turn forward by less than pi. Their spins are NaN
        (spinAt()). */
    TurningPoints turningPointsWithoutSpin(const Arc &arc, const Eigen::Vector3d &target);
}  // namespace needleplan::detail

#endif
