#ifndef NEEDLEPLAN_VALIDITY_ARC_MOTION_VALIDATOR_H
#define NEEDLEPLAN_VALIDITY_ARC_MOTION_VALIDATOR_H

#include "needleplan/search/ArcValidator.h"

#include <ompl/base/MotionValidator.h>

#include <memory>

namespace needleplan
{
    class NeedleStateSpace;

    /** \brief An OMPL motion validator for a NeedleStateSpace that checks the motion the needle
        really makes between two states: the steering arc (after its spin), not a straight
        segment and not a sampling. The arc goes to an ArcValidator (for instance an
        FclArcValidator, whose capsule chains miss no collision), the end state to the
        SpaceInformation's state validity checker.

        A motion is valid only if the needle arrives in s2: the arc ends at s2's position with
        s2's heading (the bevel is free, a spin in place costs nothing). So a planner that adds
        a sampled state the needle cannot arrive at (OMPL's RRT does, for samples within its
        range) has that motion refused, while states it gets from interpolate() always pass:
        every path such a planner returns is executable by the needle. MultiTargetInsertionPlanner uses the same
        ArcValidator for its own arcs when the SpaceInformation has this motion validator. */
    class ArcMotionValidator : public ompl::base::MotionValidator
    {
    public:
        /** \brief Checks motions of \e si (a NeedleStateSpace) with \e arcs. */
        ArcMotionValidator(const ompl::base::SpaceInformationPtr &si, std::shared_ptr<const ArcValidator> arcs);

        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /** \brief As checkMotion; on failure, \e lastValid gets the last valid state along the arc
            (found by bisection to 1e-6 of the arc) and its fraction of the motion. */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;

        /** \brief The arc check in use. */
        const std::shared_ptr<const ArcValidator> &getArcValidator() const
        {
            return arcs_;
        }

    private:
        /** True if the steering from s1 ends in s2's position and heading. */
        bool arrives(const ompl::base::State *s1, const ompl::base::State *s2) const;
        /** True if the first \e fraction of the motion from s1 towards s2 is allowed. */
        bool prefixValid(const ompl::base::State *s1, const ompl::base::State *s2, double fraction) const;

        const NeedleStateSpace *space_;
        std::shared_ptr<const ArcValidator> arcs_;
    };
}  // namespace needleplan

#endif
