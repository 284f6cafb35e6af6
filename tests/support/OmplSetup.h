// Small OMPL set-ups shared by the state-space and planner tests.
#ifndef NEEDLEPLAN_TESTS_OMPL_SETUP_H
#define NEEDLEPLAN_TESTS_OMPL_SETUP_H

#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>

#include <cmath>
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

    /** The needle's control formulation over \e space (speeds up to 1, spin rates up to pi,
        steps of \e step, 1 to \e maxSteps steps per control), valid within the bounds. */
    inline ompl::control::SpaceInformationPtr controlSpaceInformation(const ompl::base::StateSpacePtr &space,
                                                                      double step = 0.05, unsigned maxSteps = 20)
    {
        auto controls = std::make_shared<needleplan::NeedleControlSpace>(space, 1.0, M_PI);
        auto si = std::make_shared<ompl::control::SpaceInformation>(space, controls);
        si->setStatePropagator(std::make_shared<needleplan::NeedleStatePropagator>(si));
        si->setPropagationStepSize(step);
        si->setMinMaxControlDuration(1, maxSteps);
        // A raw pointer: capturing the shared pointer would make si own itself (a leak).
        ompl::control::SpaceInformation *raw = si.get();
        si->setStateValidityChecker([raw](const ompl::base::State *s) { return raw->satisfiesBounds(s); });
        si->setup();
        return si;
    }

    /** Keeps OMPL's console quiet in tests unless something is wrong. */
    /** A stock RRT (range 0.3, goal bias 0.2) on \e ss from the tip pose \e start, given a
        budget of iterations rather than seconds, so the outcome does not depend on the machine. */
    inline ompl::base::PlannerStatus solveWithRrt(ompl::geometric::SimpleSetup &ss, const needleplan::TipFrame &start,
                                                  std::size_t budget)
    {
        ompl::base::ScopedState<> state(ss.getStateSpace());
        needleplan::NeedleStateSpace::setTipFrame(state.get(), start);
        ss.setStartState(state);
        auto rrt = std::make_shared<ompl::geometric::RRT>(ss.getSpaceInformation());
        rrt->setRange(0.3);
        rrt->setGoalBias(0.2);
        ss.setPlanner(rrt);
        std::size_t iterations = 0;
        return ss.solve(
            ompl::base::PlannerTerminationCondition([&iterations, budget] { return ++iterations > budget; }));
    }

    inline void quietOmpl()
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    }
}  // namespace testing_support

#endif
