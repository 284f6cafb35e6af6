#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/TipFrame.h"
#include "needleplan/geometry/TurningPoint.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

using namespace needleplan;

namespace
{
    /** A two-target chain built by hand from the geometry core. */
    InsertionChain handMadeChain(Eigen::Vector3d &second)
    {
        const Eigen::Vector3d port(0.5, 0.5, 0.0), first(0.4, 0.6, 1.2);
        InsertionChain chain;
        chain.port = port;
        chain.order = {1, 0};
        const Arc firstArc = FirstArcFamily(port, first, 1.5).arcAt(0.3);
        chain.arcs.push_back({firstArc, 1, -1, 0.0, 0.0});  // arc, target, startsOn, turnParam, spin
        TipFrame tip = firstArc.frameAt(0.5);
        tip.spin(-2.0);
        tip.insert(0.6, 1.5);
        second = tip.position();
        const TurningPoints found = findTurningPoints(firstArc, second);
        for (const TurningPoint &tp : found)
            if (tp.next.angle < kPi)
                chain.arcs.push_back({tp.next, 0, 0, tp.s, tp.spin});
        return chain;
    }
}  // namespace

TEST(Plan, FromChainIsInsertRetractSpinInsert)
{
    Eigen::Vector3d second;
    const InsertionChain chain = handMadeChain(second);
    ASSERT_EQ(chain.arcs.size(), 2u);
    const Plan plan = Plan::fromChain(chain);
    ASSERT_EQ(plan.steps.size(), 4u);
    EXPECT_EQ(plan.steps[0].action, PlanStep::Action::Insert);
    EXPECT_EQ(plan.steps[0].reachesTarget, 2);
    EXPECT_EQ(plan.steps[1].action, PlanStep::Action::Retract);
    EXPECT_NEAR(plan.steps[1].value, 1.5 * (chain.arcs[0].arc.angle - 0.5), 1e-9);
    EXPECT_EQ(plan.steps[2].action, PlanStep::Action::Spin);
    EXPECT_NEAR(plan.steps[2].value, -2.0, 1e-9);
    EXPECT_NEAR(plan.steps[3].value, 0.6, 1e-9);
    EXPECT_EQ(plan.order, std::vector<int>({2, 1}));
    EXPECT_EQ(plan.port, chain.port);

    replay::World world;
    world.radius = 1.5;
    world.targets = {second, chain.arcs[0].arc.end()};  // target 1 is reached second
    const replay::Report report = testing_support::replayLibraryPlan(plan, world);
    EXPECT_TRUE(report.ok) << report.summary();
}

TEST(Plan, DocumentFollowsFormats)
{
    Eigen::Vector3d second;
    const nlohmann::json doc = nlohmann::json::parse(planToJson(Plan::fromChain(handMadeChain(second))));
    for (const char *key : {"feasible", "radius", "port", "insertion_direction", "bevel_direction", "order", "steps",
                            "tissue_damage", "retraction_length", "turns", "punctures"})
        EXPECT_TRUE(doc.contains(key)) << key;
    EXPECT_EQ(doc["steps"][2]["action"], "spin");
    EXPECT_NEAR(doc["steps"][2]["angle_deg"].get<double>(), toDegrees(-2.0), 1e-7);
    const nlohmann::json none = nlohmann::json::parse(planToJson(Plan::infeasible("no arc reaches target 1.")));
    EXPECT_EQ(none, nlohmann::json({{"feasible", false}, {"reason", "no arc reaches target 1."}}));
    // A reason quoting a path that is not UTF-8 (Linux allows it) still gives a valid document.
    const nlohmann::json quoting = nlohmann::json::parse(planToJson(Plan::infeasible("in the mesh obstacle /tmp/bad\xff"
                                                                                     "dir/slab.obj")));
    EXPECT_EQ(quoting["reason"], "in the mesh obstacle /tmp/bad\xEF\xBF\xBD"
                                 "dir/slab.obj");  // U+FFFD
}
