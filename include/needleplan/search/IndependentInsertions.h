#ifndef NEEDLEPLAN_SEARCH_INDEPENDENT_INSERTIONS_H
#define NEEDLEPLAN_SEARCH_INDEPENDENT_INSERTIONS_H

#include "needleplan/plan/PortGrid.h"
#include "needleplan/search/ArcValidator.h"

#include <Eigen/Core>
#include <vector>

namespace needleplan
{
    /** \brief One target reached by its own insertion from its own best port. */
    struct SingleInsertion
    {
        /** \brief False if no port of the grid reaches the target. */
        bool feasible{false};
        /** \brief The best port. */
        Eigen::Vector3d port{Eigen::Vector3d::Zero()};
        /** \brief The inserted length. */
        double length{0.0};
    };

    /** \brief The paper's baseline of one puncture per target (its Fig. 11). */
    struct IndependentInsertions
    {
        /** \brief One entry per target, in the problem's numbering. */
        std::vector<SingleInsertion> insertions;

        /** \brief True if every target is reached. */
        bool feasible() const;
        /** \brief Total inserted length. */
        double total() const;
        /** \brief Skin punctures (one per target). */
        std::size_t punctures() const
        {
            return insertions.size();
        }
    };

    /** \brief Each target by a single arc of radius \e radius from the grid port that makes it
        shortest, among \e rotationSamples rotations of the first-arc family (for validity). */
    IndependentInsertions independentFlexibleInsertions(double radius, const std::vector<Eigen::Vector3d> &targets,
                                                        const PortGrid &grid, unsigned rotationSamples,
                                                        const ArcValidator *validator);

    /** \brief Each target by a straight needle from the nearest allowed grid port. */
    IndependentInsertions independentStraightInsertions(const std::vector<Eigen::Vector3d> &targets,
                                                        const PortGrid &grid, const ArcValidator *validator);
}  // namespace needleplan

#endif
