// Small OMPL set-ups shared by the state-space and planner tests.
#ifndef NEEDLEPLAN_TESTS_OMPL_SETUP_H
#define NEEDLEPLAN_TESTS_OMPL_SETUP_H

#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>

#include <memory>

namespace testing_support
{
    /** A NeedleStateSpace with position bounds [lo, hi]^3 (per axis). */
    inline std::shared_ptr<needleplan::NeedleStateSpace> needleSpace(double radius, bool duty,
                                                                     const Eigen::Vector3d &lo,
                                                                     const Eigen::Vector3d &hi)
    {
        auto space = std::make_shared<needleplan::NeedleStateSpace>(radius, duty);
        ompl::base::RealVectorBounds bounds(3);
        for (int i = 0; i < 3; ++i)
        {
            bounds.setLow(unsigned(i), lo[i]);
            bounds.setHigh(unsigned(i), hi[i]);
        }
        space->setBounds(bounds);
        return space;
    }

    /** Keeps OMPL's console quiet in tests unless something is wrong. */
    inline void quietOmpl()
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    }
}  // namespace testing_support

#endif
