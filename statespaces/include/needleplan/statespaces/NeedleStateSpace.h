#ifndef NEEDLEPLAN_STATESPACES_NEEDLE_STATE_SPACE_H
#define NEEDLEPLAN_STATESPACES_NEEDLE_STATE_SPACE_H

#include "needleplan/geometry/PointSteering.h"
#include "needleplan/geometry/TipFrame.h"

#include <ompl/base/spaces/SE3StateSpace.h>

namespace needleplan
{
    /** \brief The pose of a bevel-tip needle's tip, as an OMPL SE(3) state, with the needle's
        arc steering.

        Frame convention: the state's rotation maps the body axes to the world; body z is the
        heading t (the insertion direction) and body x is the bevel direction b (towards the
        centre of curvature of the arc the tip cuts next), so body y is t x b. The identity
        rotation is a needle pointing along +z with its bevel along +x.

        Steering connects a pose to the position of another state with one spin and one arc
        (needleplan::steerTowards): with the fixed radius R of the paper, or, with duty-cycled
        spinning, any radius r >= R. The orientation of the state steered to is ignored; the
        connection arrives with the arc's own heading. When the point cannot be reached, the
        connection is the radius-R arc that passes closest to it.

        distance(a, b) is the connection's arc length plus its arrival error: the distance by
        which it misses b's position, and R times the angle between the heading it arrives with
        and b's heading. So it is exactly the arc length when the needle can arrive in b (b lies
        on its path from a; the bevel is free, since a spin in place costs nothing), and states
        the needle cannot arrive in rank farther. It is asymmetric and not a metric.
        interpolate(a, b, t) moves along that very arc (after the spin, for t > 0), so every
        state it makes is one the needle arrives in; with ArcMotionValidator, which refuses
        motions to any other state, every path OMPL's planners build is executable. */
    class NeedleStateSpace : public ompl::base::SE3StateSpace
    {
    public:
        /** \brief A needle with radius of curvature \e radius (> 0); \e dutyCycled allows every
            radius >= \e radius. */
        explicit NeedleStateSpace(double radius = 1.0, bool dutyCycled = false);

        /** \brief The needle's (least) radius of curvature R. */
        double getRadius() const
        {
            return radius_;
        }
        /** \brief Sets R (> 0). */
        void setRadius(double radius);
        /** \brief Whether duty-cycled spinning makes radii above R available. */
        bool isDutyCycled() const
        {
            return dutyCycled_;
        }
        /** \brief Allows (or forbids) radii above R. */
        void setDutyCycled(bool dutyCycled)
        {
            dutyCycled_ = dutyCycled;
        }
        /** \brief Distance (relative to R: 1e-9 R) within which a connection counts as reaching its point. */
        double getReachTolerance() const
        {
            return 1e-9 * radius_;
        }

        /** \brief The tip frame of \e state. */
        static TipFrame getTipFrame(const ompl::base::State *state);
        /** \brief Sets \e state to the tip frame \e frame. */
        static void setTipFrame(ompl::base::State *state, const TipFrame &frame);

        /** \brief The spin-and-arc connection from \e from towards the position of \e to. */
        PointSteering steer(const ompl::base::State *from, const ompl::base::State *to) const;
        /** \brief True if the connection from \e from reaches the position of \e to. */
        bool reaches(const ompl::base::State *from, const ompl::base::State *to) const;

        bool isMetricSpace() const override
        {
            return false;
        }
        bool hasSymmetricDistance() const override
        {
            return false;
        }
        bool hasSymmetricInterpolate() const override
        {
            return false;
        }
        double distance(const ompl::base::State *state1, const ompl::base::State *state2) const override;
        void interpolate(const ompl::base::State *from, const ompl::base::State *to, double t,
                         ompl::base::State *state) const override;
        /** \brief The state at fraction \e t of the connection \e steering from \e from. */
        void interpolate(const ompl::base::State *from, const PointSteering &steering, double t,
                         ompl::base::State *state) const;
        void sanityChecks() const override;

    private:
        double radius_;
        bool dutyCycled_;
    };
}  // namespace needleplan

#endif
