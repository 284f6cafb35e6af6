// The independent replay (tests/support/Replay.cpp) on plans with a step's "curvature"
// (docs/format.md, "Plan"): hand-built documents whose geometry is worked out by hand below,
// the accepted ones and the ones each rule must refuse.
//
// Every plan starts at the port (0, 0, 0) heading t = +z with the bevel b = +x. A piece of
// curvature k > 0 and length L turns the frame by phi = k L about t x b (= -y here) through the
// centre tip + b / k, so from the port
//     tip = (1 - cos phi, 0, sin phi) / k,   t = (sin phi, 0, cos phi),   b = (cos phi, 0, -sin phi),
// and a piece of curvature 0 moves the tip by L t with t and b fixed.
#include "support/Replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
    using nlohmann::json;

    const double kPi = std::acos(-1.0);
    const double kSqrt2 = std::sqrt(2.0);

    json point(const Eigen::Vector3d &p)
    {
        return json::array({p.x(), p.y(), p.z()});
    }

    /** A problem document: R, the steering (nullptr: absent, the default), the targets. */
    json problem(const std::vector<Eigen::Vector3d> &targets, const char *steering = "bounded_curvature",
                 double radius = 1.0)
    {
        json needle = {{"radius", radius}};
        if (steering != nullptr)
            needle["steering"] = steering;
        json doc = {{"needle", needle},
                    {"targets", json::array()},
                    {"ports", {{"x", {0.0, 0.0}}, {"y", {0.0, 0.0}}, {"z", 0.0}, {"grid", {1, 1}}}},
                    {"search", {{"rotation_samples", 1}}}};
        for (const Eigen::Vector3d &t : targets)
            doc["targets"].push_back(point(t));
        return doc;
    }

    replay::World world(const json &problemDoc)
    {
        return replay::worldFromProblem(problemDoc);
    }

    json insert(double length, int target = 0)
    {
        json step = {{"action", "insert"}, {"length", length}};
        if (target > 0)
            step["reaches_target"] = target;
        return step;
    }

    json retract(double length)
    {
        return {{"action", "retract"}, {"length", length}};
    }

    json spin(double degrees)
    {
        return {{"action", "spin"}, {"angle_deg", degrees}};
    }

    /** The step with a "curvature" member. */
    json curved(json step, const json &curvature)
    {
        step["curvature"] = curvature;
        return step;
    }

    /** A plan from the port (0, 0, 0), t = +z, b = +x. */
    json plan(const json &steps, const std::vector<int> &order, double damage, double retraction, int turns,
              double radius = 1.0)
    {
        return {{"feasible", true},
                {"radius", radius},
                {"port", {0.0, 0.0, 0.0}},
                {"insertion_direction", {0.0, 0.0, 1.0}},
                {"bevel_direction", {1.0, 0.0, 0.0}},
                {"order", order},
                {"steps", steps},
                {"tissue_damage", damage},
                {"retraction_length", retraction},
                {"turns", turns},
                {"punctures", 1}};
    }

    /** The replay refused the plan, and one failure contains \e text. */
    ::testing::AssertionResult failsWith(const replay::Report &report, const std::string &text)
    {
        if (report.ok)
            return ::testing::AssertionFailure() << "the plan was accepted";
        for (const std::string &failure : report.failures)
            if (failure.find(text) != std::string::npos)
                return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << "no failure contains '" << text << "'; the failures:\n"
                                             << report.summary();
    }

    // Arc then straight (target (2, 0, 1)): a quarter circle of radius R = 1, L = pi/2, ends at
    // (1 - cos 90, 0, sin 90) = (1, 0, 1) heading t = +x with b = -z; then 1 straight along +x.
    const Eigen::Vector3d kArcThenStraight(1.0 + 1.0, 0.0, 1.0);

    json arcThenStraightSteps()
    {
        return json::array({insert(kPi / 2), curved(insert(1.0, 1), 0)});
    }

    // Two pieces of one insertion, 45 degrees each: an arc of radius 1, L = pi/4, to
    // (1 - sqrt2/2, 0, sqrt2/2) with t = (sqrt2/2, 0, sqrt2/2), b = (sqrt2/2, 0, -sqrt2/2); then
    // curvature 0.5 (radius 2), L = pi/2, phi = pi/4: the tip moves by
    // 2 sin(phi) t + 2 (1 - cos phi) b = sqrt2 t + (2 - sqrt2) b = (sqrt2, 0, 2 - sqrt2), to
    // (1 + sqrt2/2, 0, 2 - sqrt2/2), heading +x: the insertion turns the heading by 90 degrees.
    const Eigen::Vector3d kTwoArcs(1.0 + kSqrt2 / 2, 0.0, 2.0 - kSqrt2 / 2);
}  // namespace

TEST(ReplayCurvature, AStraightInsertMovesAlongTheHeading)
{
    // Curvature 0, L = 2: from (0, 0, 0) along +z to (0, 0, 2).
    const replay::World w = world(problem({{0.0, 0.0, 2.0}}));
    EXPECT_EQ(w.steering, "bounded_curvature");
    const replay::Report report =
        replay::replayPlan(plan(json::array({curved(insert(2.0, 1), 0)}), {1}, 2.0, 0.0, 0), w);
    ASSERT_TRUE(report.ok) << report.summary();
    EXPECT_LT(report.maxTargetError, 1e-15);
    EXPECT_EQ(report.maxArcAngleDeg, 0.0);
    EXPECT_NEAR(report.maxDepth, 2.0, 1e-15);
    EXPECT_EQ(report.tissueDamage, 2.0);

    // The same length without a curvature is an arc of radius 1 and ends elsewhere.
    EXPECT_TRUE(
        failsWith(replay::replayPlan(plan(json::array({insert(2.0, 1)}), {1}, 2.0, 0.0, 0), w), "tip misses target 1"));
}

TEST(ReplayCurvature, AnArcThenAStraightPiece)
{
    const replay::World w = world(problem({kArcThenStraight}));
    const json doc = plan(arcThenStraightSteps(), {1}, kPi / 2 + 1.0, 0.0, 0);
    const replay::Report report = replay::replayPlan(doc, w);
    ASSERT_TRUE(report.ok) << report.summary();
    EXPECT_LT(report.maxTargetError, 1e-12);
    EXPECT_NEAR(report.maxArcAngleDeg, 90.0, 1e-12);  // the arc's 90 degrees plus the straight piece's 0
    EXPECT_NEAR(report.maxDepth, 1.0, 1e-12);          // the whole straight piece lies at z = 1

    // The straight piece is sampled where it is: a small sphere on the segment from (1, 0, 1)
    // to (2, 0, 1) is touched, one 0.2 above its middle is cleared by 0.1.
    json blocked = problem({kArcThenStraight});
    blocked["obstacles"] = {{{"type", "sphere"}, {"center", {1.5, 0.0, 1.0}}, {"radius", 0.01}}};
    EXPECT_TRUE(failsWith(replay::replayPlan(doc, world(blocked)), "the needle touches a sphere obstacle"));
    json clear = problem({kArcThenStraight});
    clear["obstacles"] = {{{"type", "sphere"}, {"center", {1.5, 0.0, 1.2}}, {"radius", 0.1}}};
    const replay::Report cleared = replay::replayPlan(doc, world(clear));
    ASSERT_TRUE(cleared.ok) << cleared.summary();
    EXPECT_NEAR(cleared.minClearance, 0.1, 1e-5);  // samples 1/1001 apart along the segment
}

TEST(ReplayCurvature, RetractsOverBothPiecesAndInsertsAgain)
{
    // After target 1 at (2, 0, 1) (t = +x, b = -z): back 1 along the straight piece to (1, 0, 1),
    // then pi/4 along the arc to q = (1 - sqrt2/2, 0, sqrt2/2), where t = (sqrt2/2, 0, sqrt2/2)
    // and b = (sqrt2/2, 0, -sqrt2/2). Spin 180: b = (-sqrt2/2, 0, sqrt2/2). An arc of radius 1,
    // L = pi/4 (centre q + b = (1 - sqrt2, 0, sqrt2)) moves the tip by
    // sin(45) t + (1 - cos 45) b = (1 - sqrt2/2, 0, sqrt2/2) to (2 - sqrt2, 0, sqrt2), heading
    // +z with b = -x; then 1 straight up to target 2 = (2 - sqrt2, 0, 1 + sqrt2).
    const Eigen::Vector3d second(2.0 - kSqrt2, 0.0, 1.0 + kSqrt2);
    const replay::World w = world(problem({kArcThenStraight, second}));
    json steps = arcThenStraightSteps();
    for (const json &step : {curved(retract(1.0), 0), retract(kPi / 4), spin(180.0), insert(kPi / 4),
                             curved(insert(1.0, 2), 0)})
        steps.push_back(step);
    const double damage = kPi / 2 + 1.0 + kPi / 4 + 1.0, retraction = 1.0 + kPi / 4;
    const replay::Report report = replay::replayPlan(plan(steps, {1, 2}, damage, retraction, 1), w);
    ASSERT_TRUE(report.ok) << report.summary();
    EXPECT_LT(report.maxTargetError, 1e-12);
    ASSERT_EQ(report.turningPoints.size(), 1u);
    EXPECT_LT((report.turningPoints[0] - Eigen::Vector3d(1.0 - kSqrt2 / 2, 0.0, kSqrt2 / 2)).norm(), 1e-12);
    EXPECT_NEAR(report.maxArcAngleDeg, 90.0, 1e-12);  // the first insertion; the second turns 45
    EXPECT_NEAR(report.retractionLength, retraction, 1e-15);
    EXPECT_EQ(report.turns, 1);

    // The straight piece retracted with the arc's curvature (absent: 1/R), or the arc with the
    // straight piece's: each names the step.
    json wrong = steps;
    wrong[2].erase("curvature");
    EXPECT_TRUE(failsWith(replay::replayPlan(plan(wrong, {1, 2}, damage, retraction, 1), w),
                          "steps[2].curvature: retracts with curvature 1.000000, not the curvature 0.000000 the "
                          "channel piece was cut with"));
    wrong = steps;
    wrong[3]["curvature"] = 0;
    EXPECT_TRUE(failsWith(replay::replayPlan(plan(wrong, {1, 2}, damage, retraction, 1), w),
                          "steps[3].curvature: retracts with curvature 0.000000, not the curvature 1.000000"));
    // Past the start of the straight piece in one step: the earlier piece needs a new retract.
    wrong = steps;
    wrong[2]["length"] = 1.0 + kPi / 4;
    wrong.erase(3);
    EXPECT_TRUE(failsWith(replay::replayPlan(plan(wrong, {1, 2}, damage, retraction, 1), w),
                          "retraction goes past the start of the channel piece"));
}

TEST(ReplayCurvature, HalfTheCurvatureIsACircleOfTwiceTheRadius)
{
    // Curvature 0.5 / R: a circle of radius 2 about (2, 0, 0); L = pi turns by pi/2, to (2, 0, 2)
    // heading +x. Back pi/2 (45 degrees) to (2 - sqrt2, 0, sqrt2), heading (sqrt2/2, 0, sqrt2/2);
    // a spin of 90 degrees leaves a straight piece's path alone: 1 along the heading reaches
    // (2 - sqrt2/2, 0, 3 sqrt2/2).
    const Eigen::Vector3d first(2.0, 0.0, 2.0), second(2.0 - kSqrt2 / 2, 0.0, 1.5 * kSqrt2);
    const replay::World w = world(problem({first, second}));
    const json steps = json::array({curved(insert(kPi, 1), 0.5), curved(retract(kPi / 2), 0.5), spin(90.0),
                                     curved(insert(1.0, 2), 0)});
    const replay::Report report = replay::replayPlan(plan(steps, {1, 2}, kPi + 1.0, kPi / 2, 1), w);
    ASSERT_TRUE(report.ok) << report.summary();
    EXPECT_LT(report.maxTargetError, 1e-12);
    EXPECT_NEAR(report.maxArcAngleDeg, 90.0, 1e-12);
    ASSERT_EQ(report.turningPoints.size(), 1u);
    EXPECT_LT((report.turningPoints[0] - Eigen::Vector3d(2.0 - kSqrt2, 0.0, kSqrt2)).norm(), 1e-12);

    // With R = 2 the same circle is the paper's arc, with or without "curvature": 0.5.
    const replay::World wide = world(problem({first}, "constant_curvature", 2.0));
    for (const json &step : {insert(kPi, 1), curved(insert(kPi, 1), 0.5)})
    {
        const replay::Report arc = replay::replayPlan(plan(json::array({step}), {1}, kPi, 0.0, 0, 2.0), wide);
        EXPECT_TRUE(arc.ok) << step.dump() << "\n" << arc.summary();
        EXPECT_NEAR(arc.maxArcAngleDeg, 90.0, 1e-12);
    }
    // Curvature 1/R = 1 on the circle of radius 2 ends elsewhere.
    EXPECT_TRUE(
        failsWith(replay::replayPlan(plan(json::array({insert(kPi, 1)}), {1}, kPi, 0.0, 0), world(problem({first}))),
                  "tip misses target 1"));
}

TEST(ReplayCurvature, RefusesACurvatureAboveOneOverR)
{
    const replay::World w = world(problem({{0.0, 0.0, 2.0}}));
    const json over = plan(json::array({curved(insert(2.0, 1), 1.5)}), {1}, 2.0, 0.0, 0);
    EXPECT_TRUE(
        failsWith(replay::replayPlan(over, w), "steps[0].curvature: must be in [0, 1/R] (1/R = 1.000000), not 1.5"));
    // 1/R against the problem's R: 0.75 is below 1 but above 1/R = 0.5 when R = 2.
    const json overHalf = plan(json::array({curved(insert(kPi, 1), 0.75)}), {1}, kPi, 0.0, 0, 2.0);
    EXPECT_TRUE(failsWith(replay::replayPlan(overHalf, world(problem({{2.0, 0.0, 2.0}}, "bounded_curvature", 2.0))),
                          "steps[0].curvature: must be in [0, 1/R] (1/R = 0.500000), not 0.75"));
    // A relative round-off of 1e-13 above 1/R is 1/R; 1e-9 is not.
    const json arc = plan(json::array({curved(insert(kPi / 2, 1), 1.0 + 1e-13)}), {1}, kPi / 2, 0.0, 0);
    const replay::World quarter = world(problem({{1.0, 0.0, 1.0}}, "constant_curvature"));
    const replay::Report rounded = replay::replayPlan(arc, quarter);
    EXPECT_TRUE(rounded.ok) << rounded.summary();
    json beyond = arc;
    beyond["steps"][0]["curvature"] = 1.0 + 1e-9;
    EXPECT_TRUE(failsWith(replay::replayPlan(beyond, quarter), "steps[0].curvature: must be in [0, 1/R]"));
    // On a retract too.
    const json back = plan(json::array({insert(kPi / 2, 1), curved(retract(0.1), 2.0)}), {1}, kPi / 2, 0.0, 0);
    EXPECT_TRUE(failsWith(replay::replayPlan(back, quarter), "steps[1].curvature: must be in [0, 1/R]"));
}

TEST(ReplayCurvature, RefusesANegativeCurvature)
{
    const replay::World w = world(problem({{0.0, 0.0, 2.0}}));
    EXPECT_TRUE(failsWith(replay::replayPlan(plan(json::array({curved(insert(2.0, 1), -0.1)}), {1}, 2.0, 0.0, 0), w),
                          "steps[0].curvature: must be in [0, 1/R] (1/R = 1.000000), not -0.1"));
    // -1e-13 is 0 up to round-off.
    const replay::Report rounded =
        replay::replayPlan(plan(json::array({curved(insert(2.0, 1), -1e-13)}), {1}, 2.0, 0.0, 0), w);
    EXPECT_TRUE(rounded.ok) << rounded.summary();
}

TEST(ReplayCurvature, RefusesACurvatureThatIsNotANumber)
{
    const replay::World w = world(problem({{0.0, 0.0, 2.0}}));
    for (const json &value : {json("0"), json(nullptr), json(true), json::array({0.0}), json::object()})
    {
        const replay::Report report =
            replay::replayPlan(plan(json::array({curved(insert(2.0, 1), value)}), {1}, 2.0, 0.0, 0), w);
        EXPECT_TRUE(failsWith(report, "steps[0].curvature: must be in [0, 1/R] (1/R = 1.000000), not " + value.dump()))
            << value.dump();
    }
    // Not a malformed-plan exception: the failure names the step.
    const replay::Report text =
        replay::replayPlan(plan(json::array({curved(insert(2.0, 1), "0")}), {1}, 2.0, 0.0, 0), w);
    for (const std::string &failure : text.failures)
        EXPECT_EQ(failure.find("malformed plan"), std::string::npos) << failure;
}

TEST(ReplayCurvature, AConstantCurvatureNeedleTakesOnlyArcsOfRadiusR)
{
    const json straight = plan(json::array({curved(insert(2.0, 1), 0)}), {1}, 2.0, 0.0, 0);
    for (const char *steering : {static_cast<const char *>(nullptr), "constant_curvature"})
    {
        const replay::World w = world(problem({{0.0, 0.0, 2.0}}, steering));
        EXPECT_EQ(w.steering, "constant_curvature");
        const replay::Report report = replay::replayPlan(straight, w);
        EXPECT_TRUE(failsWith(report, "steps[0].curvature: 0 is below 1/R, which needs needle.steering "
                                      "\"bounded_curvature\""));
        EXPECT_EQ(report.failures.size(), 1u) << report.summary();  // the rest replays as written
    }
    // The retract's curvature is held to the same rule.
    const replay::World w = world(problem({kArcThenStraight}, nullptr));
    const json back = plan(json::array({insert(kPi / 2, 1), curved(retract(0.5), 0.5)}), {1}, kPi / 2, 0.0, 0);
    EXPECT_TRUE(failsWith(replay::replayPlan(back, w), "steps[1].curvature: 0.5 is below 1/R"));
    // "curvature": 1/R written out is the paper's arc.
    const json arc =
        plan(json::array({curved(insert(kPi / 2, 1), 1.0), curved(retract(0.25), 1.0)}), {1}, kPi / 2, 0.0, 0);
    const replay::Report explicitArc = replay::replayPlan(arc, world(problem({{1.0, 0.0, 1.0}}, nullptr)));
    EXPECT_TRUE(explicitArc.ok) << explicitArc.summary();
}

TEST(ReplayCurvature, TheArcAngleLimitBoundsAWholeInsertion)
{
    // Two pieces of 45 degrees each, one insertion of 90 (kTwoArcs above).
    json doc = plan(json::array({insert(kPi / 4), curved(insert(kPi / 2, 1), 0.5)}), {1}, kPi / 4 + kPi / 2, 0.0, 0);
    json limited = problem({kTwoArcs});
    limited["limits"] = {{"max_arc_angle_deg", 60.0}};
    const replay::Report report = replay::replayPlan(doc, world(limited));
    EXPECT_TRUE(failsWith(report, "an insertion sweeps more than limits.max_arc_angle_deg"));
    EXPECT_EQ(report.failures.size(), 1u) << report.summary();
    EXPECT_NEAR(report.maxArcAngleDeg, 90.0, 1e-12);
    EXPECT_LT(report.maxTargetError, 1e-12);

    // A limit of 100 degrees takes it.
    json wider = problem({kTwoArcs});
    wider["limits"] = {{"max_arc_angle_deg", 100.0}};
    const replay::Report taken = replay::replayPlan(doc, world(wider));
    EXPECT_TRUE(taken.ok) << taken.summary();

    // A spin of 0 between the pieces makes two insertions of 45 degrees each: within 60.
    doc["steps"].insert(doc["steps"].begin() + 1, spin(0.0));
    doc["turns"] = 1;
    const replay::Report split = replay::replayPlan(doc, world(limited));
    EXPECT_TRUE(split.ok) << split.summary();
    EXPECT_NEAR(split.maxArcAngleDeg, 45.0, 1e-12);
}
