#ifndef NEEDLEPLAN_STATESPACES_ARC_MOTION_VALIDATOR_H
#define NEEDLEPLAN_STATESPACES_ARC_MOTION_VALIDATOR_H

#include "needleplan/geometry/TipMotion.h"
#include "needleplan/search/ArcValidator.h"

#include <ompl/base/MotionValidator.h>

#include <memory>

namespace needleplan
{
    class NeedleStateSpace;

    /** \brief An OMPL motion validator for a NeedleStateSpace that checks the motion the needle
        really makes between two states (NeedleStateSpace::motion: a spin, an insertion along
        one arc, or a retraction back along the circle just cut), not a straight segment and not
        a sampling. The arc goes to an ArcValidator (for instance an FclArcValidator, whose
        capsule chains miss no collision; without one, tip states along it go to the state
        validity checker, as OMPL's DiscreteMotionValidator does along straight motions), the
        end state to the state validity checker.

        A motion is valid only if the needle arrives in s2 (an arc that ends at s2's position
        with s2's heading, or a spin or retraction that ends in s2's pose) and s2 records exactly
        the targets s1 had plus those at s2's position. So a planner that adds a sampled state
        the needle cannot arrive at has that motion refused, while states it gets from
        interpolate() pass wherever the connection turns at most half a circle (beyond, towards
        a point behind the tip, they are refused as the whole connection is), and a path
        simplifier can never drop a target from a path:
        every path OMPL's planners and simplifiers build is executable and keeps its targets.
        MultiTargetInsertionPlanner installs one (with the default arc check) on a
        SpaceInformation that has OMPL's DiscreteMotionValidator, and uses its ArcValidator for
        its own arcs. */
    class ArcMotionValidator : public ompl::base::MotionValidator
    {
    public:
        /** \brief Checks motions of \e si (a NeedleStateSpace) with \e arcs (null: sampled with
            the state validity checker). */
        explicit ArcMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                    std::shared_ptr<const ArcValidator> arcs = nullptr);

        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
        /** \brief As checkMotion; on failure, \e lastValid gets the last valid state along the motion
            (found by bisection to 1e-6 of the arc) and its fraction of the motion. */
        bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                         std::pair<ompl::base::State *, double> &lastValid) const override;

        /** \brief The arc check in use (null: sampling with the state validity checker). */
        const std::shared_ptr<const ArcValidator> &getArcValidator() const
        {
            return arcs_;
        }

    private:
        /** True if the first \e fraction of \e motion from s1 is allowed. */
        bool prefixValid(const ompl::base::State *s1, const TipMotion &motion, double fraction) const;
        /** One piece (arc, or straight when \e curvature is 0) of signed \e length from \e start. */
        bool pieceValid(const TipFrame &start, double length, double curvature) const;
        /** The arc of signed \e length from \e start checked by the ArcValidator. */
        bool sweptValid(const TipFrame &start, double length, double curvature) const;
        /** The same arc sampled with the SpaceInformation's state validity checker. */
        bool sampledValid(const TipFrame &start, double length, double curvature) const;

        const NeedleStateSpace *space_;
        std::shared_ptr<const ArcValidator> arcs_;
    };
}  // namespace needleplan

#endif
