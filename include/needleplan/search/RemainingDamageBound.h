#ifndef NEEDLEPLAN_SEARCH_REMAINING_DAMAGE_BOUND_H
#define NEEDLEPLAN_SEARCH_REMAINING_DAMAGE_BOUND_H

#include "needleplan/geometry/Arc.h"
#include "needleplan/geometry/Shapes.h"

#include <Eigen/Core>
#include <vector>

namespace needleplan
{
    /** \brief A lower bound on the length still to insert to reach every one of \e remaining
        from a chain whose later arcs may start only on \e reachable (the arcs the needle can
        retract to) or on arcs inserted after them.

        The new arcs form one connected set that touches \e reachable and holds every remaining
        target, so their length is at least that of a Steiner tree joining the targets to the
        reachable set. That is at least the largest target-to-set distance, and at least half
        the minimum spanning tree over the targets and the set (an optimal Steiner tree, walked
        around twice, visits every terminal). The bound is the larger of the two; it ignores the
        curvature, so it is valid for any radius. Returns 0 when nothing remains and +infinity
        when \e reachable is empty but targets remain. */
    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Eigen::Vector3d> &remaining);
    /** \brief The same bound when the reachable channel also has straight pieces (bounded curvature). */
    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                const std::vector<Eigen::Vector3d> &remaining);
    /** \brief remainingDamageBound over the \e targets whose bit is set in \e remaining (the
        search's form: no copies, no allocation). \e distances, if given, holds
        (targets[i] - targets[j]).norm() at i n + j (n targets), computed once by the caller. */
    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                const std::vector<Eigen::Vector3d> &targets, unsigned remaining,
                                const double *distances = nullptr);
    /** \brief Each target whose bit is set in \e which: its distance to the nearest of
        \e reachable, into \e toSet[t] for target t (the other entries are left as they are):
        the distances remainingDamageBound() takes, the same doubles, for a caller that keeps them. */
    void reachableSetDistances(const std::vector<Arc> &reachable, const std::vector<Eigen::Vector3d> &targets,
                               unsigned which, double *toSet);
    /** \brief remainingDamageBound(reachable, {}, targets, remaining, distances) from the
        remaining targets' distances to \e reachable as reachableSetDistances() gives them
        (\e toSet[t] for target t): the same double. */
    double remainingDamageBoundFromSetDistances(const double *toSet, const std::vector<Eigen::Vector3d> &targets,
                                                unsigned remaining, const double *distances = nullptr);
    /** \brief The same bound with the needle's curvature (at most 1/\e radius) taken into account.

        The new arcs hold, for every remaining target, a path from a point of the channel to it
        that leaves along the channel's heading there and bends at most 1/R: one insertion, or
        several, each starting tangent to the one before. Such a path is at least as long as
        leastLengthToOffset of the target's distance from the channel's nearest tangent line, and
        as the distance. That larger length replaces the distance to the set: as the farthest
        target's, and as each target's edge to the set in the spanning tree (an optimal tree
        walked around twice enters each of its branches from the set along such a path and
        leaves it along one reversed). It is never below remainingDamageBound, and far above it
        for targets beside the channel, which the needle cannot reach sideways. */
    double curvatureAwareDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                     const std::vector<Eigen::Vector3d> &remaining, double radius);
    /** \brief curvatureAwareDamageBound over the \e targets whose bit is set in \e remaining
        (\e distances as for remainingDamageBound). */
    double curvatureAwareDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                     const std::vector<Eigen::Vector3d> &targets, unsigned remaining, double radius,
                                     const double *distances = nullptr);
    /** \brief The same bound from each remaining target's distance to the reachable set, or any
        lower bound on it, \e toSet[i] for \e remaining[i]: the bound does not increase when a
        distance decreases, so lower bounds on the distances give a lower bound (the certificate
        of ContinuousBound.h). */
    double remainingDamageBoundFromDistances(const std::vector<double> &toSet,
                                             const std::vector<Eigen::Vector3d> &remaining);
}  // namespace needleplan

#endif
