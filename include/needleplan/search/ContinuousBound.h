#ifndef NEEDLEPLAN_SEARCH_CONTINUOUS_BOUND_H
#define NEEDLEPLAN_SEARCH_CONTINUOUS_BOUND_H

#include "needleplan/plan/PortGrid.h"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace needleplan
{
    /** \brief How far the certificate's branch and bound may go (continuousLowerBound). */
    struct ContinuousBoundSettings
    {
        /** \brief Cells of (port, rotation) bounded before it stops; the bound reached is valid. */
        std::size_t maxCells{5000};
        /** \brief Boxes bounded within this fraction of the incumbent are not split further. */
        double relativeGap{1e-9};
    };

    /** \brief A lower bound on the least damage over the continuous port region and rotation circle. */
    struct ContinuousBound
    {
        /** \brief No plan of any order, from any port of the rectangle at any first-arc rotation,
            has less damage (never above the incumbent it was given). */
        double lowerBound{0.0};
        /** \brief Cells bounded. */
        std::size_t cells{0};
        /** \brief True if every box was bounded within ContinuousBoundSettings::relativeGap of the
            incumbent (the incumbent is then optimal to that tolerance); false if the cell budget
            ended first. */
        bool closed{false};
    };

    /** \brief A certificate for the constant-curvature search without a template or intermediate
        turns: the least damage of any chain reaching \e targets (every order) with first arcs of
        radius \e radius from any port of the rectangle of \e ports, at any rotation, is at least
        ContinuousBound::lowerBound. A spatial branch and bound over boxes of (x, y, rotation):
        on each box, the first arc's length is bounded by the nearest port of the box, and the
        damage still to come by the Steiner-type bound of RemainingDamageBound.h from the box's
        middle first arc, its distances lowered by how far any first arc of the box strays from
        it (docs/algorithms.md proves both). Obstacles, limits and the arcs' curvature after the
        first are ignored, so it is a bound, never an estimate. Boxes whose bound reaches
        \e incumbent (a plan's damage), to a relative tolerance, are dropped. Deterministic and single-threaded. */
    ContinuousBound continuousLowerBound(double radius, const std::vector<Eigen::Vector3d> &targets,
                                         const PortGrid &ports, double incumbent,
                                         const ContinuousBoundSettings &settings = {});
}  // namespace needleplan

#endif
