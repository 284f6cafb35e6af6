#ifndef NEEDLEPLAN_PLAN_PATH_RESAMPLING_H
#define NEEDLEPLAN_PLAN_PATH_RESAMPLING_H

#include <Eigen/Core>

#include <cstddef>
#include <vector>

/** \file
    \brief Points along a path no farther apart than a spacing, for files that draw the path
    (a Slicer curve, a tube mesh): the caller samples each arc with arcSteps() and fills straight
    runs with resamplePolyline(). */

namespace needleplan
{
    /** \brief The most points drawnPathSpacing() asks of one drawn path. */
    constexpr std::size_t kMostDrawnPoints = 100000;

    /** \brief The spacing docs/format.md asks of a drawn path \e pathLength long: 1 mm, or R/50
        for a tighter curvature radius R (mm), so that a spline through the points stays on the
        arcs; but never below pathLength / kMostDrawnPoints, so that a path of a problem at an
        enormous scale (R in metres read as millimetres) stays a file Slicer can draw. */
    double drawnPathSpacing(double radius, double pathLength);

    /** \brief The fewest equal steps that cut an arc of radius \e radius and angle \e angle
        (radians, >= 0) into chords no longer than \e maxSpacing: the least n with
        2 R sin(angle / 2n) <= h (at least 1; 1 whenever h >= 2R, as no chord is longer than
        2R). Throws std::invalid_argument unless radius and maxSpacing are finite and > 0 and
        angle finite and >= 0. */
    std::size_t arcSteps(double radius, double angle, double maxSpacing);

    /** \brief \e polyline with points added on each segment, evenly, so that no two consecutive
        points are farther apart than \e maxSpacing; every original vertex is kept, bit for bit
        and in order (coincident vertices included). Throws std::invalid_argument for a
        maxSpacing that is not finite and > 0, or a non-finite vertex. */
    std::vector<Eigen::Vector3d> resamplePolyline(const std::vector<Eigen::Vector3d> &polyline, double maxSpacing);
}  // namespace needleplan

#endif
