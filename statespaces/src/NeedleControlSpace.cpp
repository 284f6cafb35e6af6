#include "needleplan/statespaces/NeedleControlSpace.h"

namespace needleplan
{
    NeedleControlSpace::NeedleControlSpace(const ompl::base::StateSpacePtr &stateSpace, double maxSpeed,
                                           double maxSpinRate)
      : ompl::control::RealVectorControlSpace(stateSpace, 2)
    {
        setName("Needle" + getName());
        ompl::base::RealVectorBounds bounds(2);
        bounds.setLow(INSERTION_SPEED, 0.0);
        bounds.setHigh(INSERTION_SPEED, maxSpeed);
        bounds.setLow(SPIN_RATE, -maxSpinRate);
        bounds.setHigh(SPIN_RATE, maxSpinRate);
        setBounds(bounds);
    }
}  // namespace needleplan
