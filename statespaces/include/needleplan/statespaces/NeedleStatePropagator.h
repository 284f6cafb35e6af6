#ifndef NEEDLEPLAN_STATESPACES_NEEDLE_STATE_PROPAGATOR_H
#define NEEDLEPLAN_STATESPACES_NEEDLE_STATE_PROPAGATOR_H

#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>

namespace needleplan
{
    class NeedleStateSpace;

    /** \brief Exact propagation of the needle's controls (NeedleControlSpace): inserting at
        speed v while spinning at rate w for a duration T is the screw motion of the constant
        body twist (curvature 1/R about t x b, w about t, v along t), integrated in closed form
        by TipFrame::screw (Rodrigues' formula, no time stepping). Constant controls therefore
        compose exactly: propagating T1 then T2 equals propagating T1 + T2. */
    class NeedleStatePropagator : public ompl::control::StatePropagator
    {
    public:
        /** \brief A propagator for \e si, whose state space must be a NeedleStateSpace. */
        explicit NeedleStatePropagator(const ompl::control::SpaceInformationPtr &si);

        void propagate(const ompl::base::State *state, const ompl::control::Control *control, double duration,
                       ompl::base::State *result) const override;
        bool canPropagateBackward() const override
        {
            return true;
        }

    private:
        const NeedleStateSpace *space_;
    };
}  // namespace needleplan

#endif
