#ifndef NEEDLEPLAN_VALIDITY_FCL_ARC_VALIDATOR_H
#define NEEDLEPLAN_VALIDITY_FCL_ARC_VALIDATOR_H

#include "needleplan/search/ArcValidator.h"
#include "needleplan/validity/ObstacleEnvironment.h"

#include <memory>

namespace needleplan
{
    /** \brief Arc validity against an ObstacleEnvironment, with a guarantee.

        The needle along an arc (its centre line, or a tube of radius needleRadius around it) is
        covered by a chain of FCL capsules, one per chord, each inflated by its chord's sagitta
        s = R (1 - cos(dtheta / 2)); the arc lies within s of its chord, so the chain covers the
        needle and no collision is missed. A capsule point is within needleRadius + 2 s of the
        arc, so an arc is rejected wrongly only if its true clearance is below 2 s: the chords
        are made short enough that 2 s <= tolerance. */
    class FclArcValidator : public ArcValidator
    {
    public:
        /** \brief Checks against \e environment for a needle of radius \e needleRadius (>= 0) with
            the false-alarm tolerance \e tolerance (> 0). */
        FclArcValidator(std::shared_ptr<const ObstacleEnvironment> environment, double needleRadius, double tolerance);

        bool isArcValid(const Arc &arc) const override;
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override;

        /** \brief A lower bound on the distance from the needle along \e arc to the nearest
            obstacle, at most the tolerance below the true one (0 if they touch, +infinity without obstacles). */
        double clearance(const Arc &arc) const;
        /** \brief The fraction of \e arc before its first capsule that collides (1 if none does). */
        double validFraction(const Arc &arc) const;
        /** \brief How many capsules cover \e arc. */
        unsigned capsuleCount(const Arc &arc) const;
        /** \brief The false-alarm tolerance. */
        double tolerance() const
        {
            return tolerance_;
        }

    private:
        /** Index of the first colliding capsule, or capsuleCount(arc) if none. */
        unsigned firstCollision(const Arc &arc) const;
        bool mayTouch(const Arc &arc) const;

        std::shared_ptr<const ObstacleEnvironment> environment_;
        double needleRadius_;
        double tolerance_;
    };
}  // namespace needleplan

#endif
