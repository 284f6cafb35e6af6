#ifndef NEEDLEPLAN_STATESPACES_NEEDLE_STATE_SPACE_H
#define NEEDLEPLAN_STATESPACES_NEEDLE_STATE_SPACE_H

#include "needleplan/Limits.h"
#include "needleplan/geometry/PointSteering.h"
#include "needleplan/geometry/TipFrame.h"
#include "needleplan/geometry/TipMotion.h"

#include <ompl/base/spaces/SE3StateSpace.h>

#include <cstdint>
#include <vector>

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

        Motions: between two states the needle makes one of its primitives (needleplan::tipMotion):
        a spin in place, an insertion (a spin, one arc of at most half a circle arriving with the
        state's heading, then a spin to its bevel) or a retraction back along the tip's circle.
        interpolate(a, b, t) follows that primitive (for states no primitive joins, the
        spin-and-arc connection towards b's position); distance(a, b) is its tissue damage: the
        arc length of an insertion, 0 for a spin or a retraction. For states no primitive joins,
        it is the connection's arc length plus its arrival error (the distance by which it misses
        b's position, and R times the angle between the heading it arrives with and b's), so they
        rank farther. So the length of a path is its tissue damage, as TissueDamageObjective
        counts it. distance is asymmetric and not a metric.

        Targets reached: each state also records which targets of the space's target list
        (setTargets(), set by MultiTargetGoal) the tip has reached, as a bit mask. interpolate()
        and the control propagator carry it along: the result has the mask of the state it starts
        from plus the targets within the reach tolerance of its position. ArcMotionValidator
        accepts a motion only if the mask of its end state is exactly that, so a path can only
        gain a target at a state that sits on it, and a simplifier that skips such a state makes
        an invalid motion: every target stays on the path, in its order. */
    class NeedleStateSpace : public ompl::base::SE3StateSpace
    {
    public:
        /** \brief A tip pose and the targets reached so far. */
        class StateType : public ompl::base::SE3StateSpace::StateType
        {
        public:
            /** \brief Bit i set: target i of the space's target list has been reached. */
            std::uint32_t reached{0};
        };

        /** \brief The most targets a state records. */
        static constexpr std::size_t kMaxTargets = 32;

        /** \brief A needle with radius of curvature \e radius (limit::kMinRadius to
            limit::kMaxMagnitude, as a problem file's; otherwise ompl::Exception); \e dutyCycled allows every
            radius >= \e radius. */
        explicit NeedleStateSpace(double radius = 1.0, bool dutyCycled = false);

        /** \brief The needle's (least) radius of curvature R. */
        double getRadius() const
        {
            return radius_;
        }
        /** \brief Sets R (limit::kMinRadius to limit::kMaxMagnitude; otherwise ompl::Exception). */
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
            return limit::kReachTolerance * radius_;
        }

        /** \brief The targets whose reaching states record, each reached within \e tolerance
            (at least getReachTolerance()); at most kMaxTargets, finite. */
        void setTargets(std::vector<Eigen::Vector3d> targets, double tolerance);
        /** \brief The targets states record. */
        const std::vector<Eigen::Vector3d> &getTargets() const
        {
            return targets_;
        }
        /** \brief The distance within which the tip reaches a target. */
        double getTargetTolerance() const
        {
            return targetTolerance_;
        }
        /** \brief The mask of the targets within the target tolerance of \e position. */
        std::uint32_t targetsAt(const Eigen::Vector3d &position) const;
        /** \brief The mask with every target set. */
        std::uint32_t allTargets() const;
        /** \brief The targets \e state has reached. */
        static std::uint32_t getReached(const ompl::base::State *state);
        /** \brief Sets the targets \e state has reached. */
        static void setReached(ompl::base::State *state, std::uint32_t reached);
        /** \brief The mask a state at the end of a motion from \e from must have: \e from's and
            the targets at \e to's position. */
        std::uint32_t reachedAfter(const ompl::base::State *from, const ompl::base::State *to) const;
        /** \brief The needle motion from \e from to \e to (needleplan::tipMotion). */
        TipMotion motion(const ompl::base::State *from, const ompl::base::State *to) const;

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

        ompl::base::State *allocState() const override;
        void freeState(ompl::base::State *state) const override;
        void copyState(ompl::base::State *destination, const ompl::base::State *source) const override;
        bool equalStates(const ompl::base::State *state1, const ompl::base::State *state2) const override;
        unsigned int getSerializationLength() const override;
        void serialize(void *serialization, const ompl::base::State *state) const override;
        void deserialize(ompl::base::State *state, const void *serialization) const override;
        void printState(const ompl::base::State *state, std::ostream &out) const override;
        /** \brief Uniform poses; the samples have reached no target. */
        ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;

    private:
        double radius_;
        bool dutyCycled_;
        std::vector<Eigen::Vector3d> targets_;
        double targetTolerance_{0.0};
    };
}  // namespace needleplan

#endif
