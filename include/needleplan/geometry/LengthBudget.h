#ifndef NEEDLEPLAN_GEOMETRY_LENGTH_BUDGET_H
#define NEEDLEPLAN_GEOMETRY_LENGTH_BUDGET_H

#include "needleplan/geometry/Arc.h"

#include <Eigen/Core>

namespace needleplan
{
    /** \brief Rules out, surely and for a few multiplications, the starts from which no needle
        path within a length budget reaches a point.

        A path of curvature at most 1/R that starts at q heading along h and reaches p is at least
        as long as the chord |p - q| and at least leastLengthToOffset() of p's distance from the
        line through q along h. Both are compared squared against limits worked out once for the
        budget (one cosine), with a relative margin of 1e-9 that keeps every start within the
        budget in exact arithmetic: a search that drops the paths above a ceiling may skip the
        starts this rules out and find the same paths. */
    class LengthBudget
    {
    public:
        /** \brief Paths of length at most \e length (none if negative or NaN) and curvature at
            most 1 / \e radius. */
        LengthBudget(double length, double radius);

        /** \brief False only if every such path from \e start, heading along the unit vector
            \e heading, to \e point is longer than the budget. */
        bool mayReach(const Eigen::Vector3d &start, const Eigen::Vector3d &heading, const Eigen::Vector3d &point) const
        {
            const Eigen::Vector3d d = point - start;
            return !(d.squaredNorm() > chordSquared_) && !(d.cross(heading).squaredNorm() > offsetSquared_);
        }

        /** \brief mayReach() for a start and heading known to round-off: true whenever
            mayReach(start', heading', point) is, for every start' and heading' with
            |start' - start| <= \e tolerance and |heading' - heading| <= \e headingTolerance. */
        bool mayReachNear(const Eigen::Vector3d &start, const Eigen::Vector3d &heading, const Eigen::Vector3d &point,
                          double tolerance, double headingTolerance) const;

        /** \brief False only if every such path that leaves a point of \e channel along the
            channel's heading there and reaches \e point is longer than the budget: the distance
            to the channel's circle and to the nearest of its tangent lines, bounded below without
            a trigonometric function. */
        bool mayReachFrom(const Arc &channel, const Eigen::Vector3d &point) const;

    private:
        /** The chord and offset beyond which no path of the budget ends (-1: none at all), and
            their squares. */
        double chord_;
        double offset_;
        double chordSquared_;
        double offsetSquared_;
    };
}  // namespace needleplan

#endif
