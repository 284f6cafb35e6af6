// Glue between the library's plans and the independent replay.
#ifndef NEEDLEPLAN_TESTS_PLAN_CHECKS_H
#define NEEDLEPLAN_TESTS_PLAN_CHECKS_H

#include "needleplan/plan/Plan.h"
#include "needleplan/plan/PlanWriter.h"
#include "support/Replay.h"

#include <string>

namespace testing_support
{
    inline std::string examplePath(const std::string &name)
    {
        return std::string(NEEDLEPLAN_SOURCE_DIR) + "/examples/" + name;
    }

    /** Replays the plan document the library writes for \e plan. */
    inline replay::Report replayLibraryPlan(const needleplan::Plan &plan, const replay::World &world)
    {
        return replay::replayPlan(nlohmann::json::parse(needleplan::planToJson(plan)), world);
    }
}  // namespace testing_support

#endif
