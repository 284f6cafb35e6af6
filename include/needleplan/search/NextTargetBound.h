#ifndef NEEDLEPLAN_SEARCH_NEXT_TARGET_BOUND_H
#define NEEDLEPLAN_SEARCH_NEXT_TARGET_BOUND_H

#include "needleplan/geometry/Arc.h"

#include "needleplan/Limits.h"

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace needleplan
{
    /** \brief A lower bound on the damage still to come after a chain when its next insertion
        leaves the channel at a given start and reaches target \e next, and every target of
        \e remaining must be reached after it: for the legs through waypoints, before their
        turning points are found.

        The path from the start q to the next target t is at least its chord c = |q - t| long.
        Every point x of a path of length L from q to t has |q - x| + |x - t| <= L, so a later
        target u is at least (|q - u| + |t - u| - L) / 2 from it, and at least D(u) from the
        chain's channel; every later insertion starts on one of the two, so the damage after t is
        at least max over u of min(D(u), (|q - u| + |t - u| - L) / 2). With the path's own length
        the sum does not decrease in L, so it is least at L = c:
        c + max over u of min(D(u), (|q - u| + |t - u| - c) / 2). That is never above the path's
        length plus remainingDamageBound() after it (which is at least the farthest target's
        distance from the new channel), so a cut by it drops only what that bound drops. */
    class NextTargetBound
    {
    public:
        /** \brief For chains whose later insertions may start on \e channel (the chain's arcs the
            needle can retract to), with the targets whose bit is set in \e remaining (not
            \e next) still to reach after \e next (beyond limit::kMaxTargets of them the rest are
            left out, which only weakens the bound). */
        NextTargetBound(const std::vector<Arc> &channel, const std::vector<Eigen::Vector3d> &targets, int next,
                        unsigned remaining);

        /** \brief The bound for a next insertion that starts at \e start. */
        double from(const Eigen::Vector3d &start) const;

    private:
        /** A target to reach after the next one. */
        struct Later
        {
            Eigen::Vector3d point;
            double toChannel;  // D(u)
            double toNext;     // |t - u|
        };
        Eigen::Vector3d next_;
        std::array<Later, limit::kMaxTargets> later_;  // the first count_: no allocation
        std::size_t count_{0};
    };
}  // namespace needleplan

#endif
