#ifndef NEEDLEPLAN_SRC_GEOMETRY_TURNING_POINT_CANDIDATES_H
#define NEEDLEPLAN_SRC_GEOMETRY_TURNING_POINT_CANDIDATES_H

// Internal to the library: the root finding of findTurningPoints() without building the
// turning points, for searches that need only some of them. Not installed.

#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/TurningPoint.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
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

    /** All of screenedTurningPointCandidates() for one target that does not depend on where
        the arc ends: the closed form's roots on the arc's circle. A search that asks again for
        arcs of the same circle cut shorter (the channel a needle retracts along) keeps it. */
    struct CircleRoots
    {
        enum class Kind : unsigned char
        {
            none,        ///< no root (or ruled out by the filter or the clear-miss screen)
            everyPoint,  ///< the target lies on the circle: the arc's ends are the candidates
            roots        ///< the roots psi -+ delta
        };
        Kind kind{Kind::none};
        bool screen{false};    // the screen of roots off the arc applies
        bool backward{false};  // the root psi + delta surely turns backward
        double x{0.0}, y{0.0}, rho{0.0};  // the target in the arc's frame, rho = |(x, y)|
        double c{0.0}, sd{0.0};           // cos(delta), sin(delta)
        std::array<double, 2> cosRoot{}, sinRoot{};  // the roots' directions, scaled by rho
        double psi{std::numeric_limits<double>::quiet_NaN()};    // atan2(y, x), once needed
        double delta{std::numeric_limits<double>::quiet_NaN()};  // acos(c), once needed
    };

    /** The CircleRoots of screenedTurningPointCandidates(arc, target, filter, ...). */
    CircleRoots screenedCircleRoots(const Arc &arc, const Eigen::Vector3d &target, bool filter);

    /** The candidates on the arc of \e roots' circle that ends at \e angle (\e endCos and
        \e endSin its cosine and sine, or NaN): screenedTurningPointCandidates() of that arc, the
        same doubles. Computes \e roots' psi and delta the first time they are needed. */
    std::size_t candidatesOn(CircleRoots &roots, double angle, double endCos, double endSin,
                             std::array<double, 2> &s);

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
