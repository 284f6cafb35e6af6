// The general entry region (docs/format.md, "ports": origin, u, v, spacing, grid, direction):
// the reader, the validation, the writer, and plans found in the template's frame and placed
// back in the problem's coordinates, each replayed independently in the problem's frame.
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/plan/SolverFrame.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"
#include "support/ProblemErrors.h"
#include "support/SeededProblems.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace needleplan;
using testing_support::problemErrorOf;

using testing_support::worldOf;

namespace
{
    /** \e flat on a template whose frame is \e motion: its targets and spheres moved by it too. */
    Problem movedBy(const Problem &flat, const Eigen::Isometry3d &motion)
    {
        Problem placed = flat;
        placed.portFrame = motion;
        for (Eigen::Vector3d &t : placed.targets)
            t = motion * t;
        for (Sphere &s : placed.spheres)
            s.center = motion * s.center;
        return placed;
    }

    /** A template below a small gland: holes every 5 along +x and -z, the needle moving up +y. */
    std::string templateText(const std::string &ports, const std::string &extra = "",
                             const std::string &steering = "bounded_curvature")
    {
        return R"({"needle": {"radius": 60, "steering": ")" + steering + R"("},
            "targets": [[0.5, 12, -4.5], [-1.5, 24, -5.5]],
            "ports": )" + ports + R"(,
            "search": {"rotation_samples": 16)" + extra + "}}";
    }

    const std::string kTemplate = R"({"origin": [-10, 0, 10], "u": [1, 0, 0], "v": [0, 0, -1],
        "spacing": [5, 5], "grid": [5, 5], "direction": "normal"})";

    /** \e text with its first \e from replaced by \e to (which must be there). */
    std::string replaced(std::string text, const std::string &from, const std::string &to)
    {
        const std::size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    }


    /** The shortest bounded-curvature insertion from \e port along the unit heading \e n to
        \e target, computed here independently: an arc of radius R bending towards the target,
        swept by phi until the target lies straight ahead, found by bisection on the sign of
        the target's side of the heading. Infinity inside the horn torus (no such phi). */
    double csLengthAlongNormal(const Eigen::Vector3d &port, const Eigen::Vector3d &n, const Eigen::Vector3d &target,
                               double R)
    {
        const Eigen::Vector3d q = target - port;
        const double h = q.dot(n);
        const Eigen::Vector3d lateral = q - h * n;
        const double d = lateral.norm();
        if (d == 0.0)
            return h > 0.0 ? h : INFINITY;
        // In the plane (a = lateral, b = n): after phi the tip is at R(1 - cos, sin) with heading
        // (sin, cos); side(phi) > 0 while the target is still to the turning side of the heading.
        auto side = [&](double phi) {
            const double a = d - R * (1.0 - std::cos(phi)), b = h - R * std::sin(phi);
            return a * std::cos(phi) - b * std::sin(phi);
        };
        if (side(M_PI) > 0.0)
            return INFINITY;
        double lo = 0.0, hi = M_PI;
        for (int k = 0; k < 200; ++k)
        {
            const double mid = 0.5 * (lo + hi);
            (side(mid) > 0.0 ? lo : hi) = mid;
        }
        const double phi = 0.5 * (lo + hi);
        const double a = d - R * (1.0 - std::cos(phi)), b = h - R * std::sin(phi);
        if (a * std::sin(phi) + b * std::cos(phi) < 0.0)
            return INFINITY;  // the target would be behind: inside the torus
        return R * phi + std::hypot(a, b);
    }
}  // namespace

TEST(TemplatePorts, ReadsHolesAtOriginPlusSpacingAlongUAndV)
{
    const Problem p = parseProblem(templateText(kTemplate), "p.json");
    EXPECT_EQ(p.entryDirection, EntryDirection::Normal);
    ASSERT_EQ(p.ports.size(), 25u);
    for (std::size_t j = 0; j < 5; ++j)
        for (std::size_t i = 0; i < 5; ++i)
            EXPECT_EQ(p.portFrame * p.ports.port(j * 5 + i),
                      Eigen::Vector3d(-10.0 + 5.0 * double(i), 0.0, 10.0 - 5.0 * double(j)));
    EXPECT_EQ(p.portFrame.linear().col(2), Eigen::Vector3d(0, 1, 0));  // n = u x v, into the body
    // The targets stay in the problem's coordinates; inSolverFrame() gives their depth along n.
    EXPECT_EQ(p.targets[0], Eigen::Vector3d(0.5, 12, -4.5));
    EXPECT_EQ(inSolverFrame(p).targets[0], Eigen::Vector3d(10.5, 14.5, 12));
    // The x/y/z form may ask for a template's heading too.
    const Problem rectangle = parseProblem(
        replaced(
            replaced(templateText(R"({"x": [-5, 5], "y": [-5, 5], "z": 0, "grid": [3, 3], "direction": "normal"})"),
                     "12, -4.5", "-4.5, 12"),
            "24, -5.5", "-5.5, 24"),
        "p.json");
    EXPECT_EQ(rectangle.entryDirection, EntryDirection::Normal);
    EXPECT_TRUE(isIdentityFrame(rectangle.portFrame));
}

TEST(TemplatePorts, AWaypointPlaneAboveTheTemplateNamesItsPlane)
{
    // A template has no ports.z: its waypoint depths are along its normal, from its plane, so
    // the error names the plane, not a member.
    EXPECT_EQ(problemErrorOf(templateText(kTemplate, R"(, "intermediate_depths": [-1])", "constant_curvature")),
              "p.json: field 'search.intermediate_depths[0]': must lie below the skin plane (z > 0)");
    EXPECT_EQ(problemErrorOf(templateText(R"({"x": [-5, 5], "y": [-5, 5], "z": 2, "grid": [3, 3]})",
                                          R"(, "intermediate_depths": [1])", "constant_curvature")),
              "p.json: field 'search.intermediate_depths[0]': must lie below the skin plane (z > 2)");
}

TEST(TemplatePorts, BadTemplatesNameTheField)
{
    auto ports = [](const std::string &u, const std::string &v, const std::string &spacing,
                    const std::string &more = "") {
        return templateText(R"({"origin": [0, 0, 0], "u": )" + u + R"(, "v": )" + v + R"(, "spacing": )" + spacing +
                            R"(, "grid": [3, 3])" + more + "}");
    };
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0.1, 0, -1]", "[5, 5]")),
              "p.json: field 'ports.v': must be orthogonal to ports.u (the cosine of their angle is 0.099503719021)");
    EXPECT_EQ(problemErrorOf(ports("[0, 0, 0]", "[0, 0, -1]", "[5, 5]")),
              "p.json: field 'ports.u': must be a non-zero vector");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[0, 5]")),
              "p.json: field 'ports.spacing[0]': must be > 0, not 0");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[5, -1]")),
              "p.json: field 'ports.spacing[1]': must be > 0, not -1");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[5]")),
              "p.json: field 'ports.spacing': must have 2 entries, not 1");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[5, 6e11]")),
              "p.json: field 'ports.spacing[1]': spans 1.2e+12 over ports.grid, more than the limit of 1e+12");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[5, 5]", R"(, "direction": "up")")),
              "p.json: field 'ports.direction': must be \"free\" or \"normal\", not \"up\"");
    EXPECT_EQ(problemErrorOf(ports("[1, 0, 0]", "[0, 0, -1]", "[5, 5]", R"(, "z": 0)")),
              "p.json: unknown field 'ports.z'");
    EXPECT_EQ(problemErrorOf(ports("[1, NaN, 0]", "[0, 0, -1]", "[5, 5]")).substr(0, 26), "p.json: malformed JSON at ");
    // A template's heading is fixed: a constant-curvature needle and refinement are refused.
    EXPECT_EQ(problemErrorOf(templateText(kTemplate, "", "constant_curvature")),
              "p.json: field 'ports.direction': \"normal\" needs needle.steering \"bounded_curvature\": a "
              "constant-curvature needle held along the normal reaches only the points of one torus per port");
    EXPECT_EQ(problemErrorOf(templateText(kTemplate, R"(, "refine": true)")),
              "p.json: field 'search.refine': a template's ports and headings are fixed (ports.direction "
              "\"normal\"), so there is nothing to refine");
    // Targets must lie beyond the template plane, along n.
    EXPECT_EQ(problemErrorOf(replaced(templateText(kTemplate), "[0.5, 12, -4.5]", "[0.5, -2, -4.5]")),
              "p.json: field 'targets[0] (0.5, -2, -4.5)': lies on the skin side of the template plane (its "
              "depth along the normal is -2)");
}

TEST(TemplatePorts, BoxesNeedAFrameAlongTheAxes)
{
    const std::string tilted = R"({"origin": [0, 0, 0], "u": [1, 1, 0], "v": [-1, 1, 0], "spacing": [1, 1],
        "grid": [3, 3]})";
    const std::string text = R"({"needle": {"radius": 60}, "targets": [[0, 0, 5]], "ports": )" + tilted +
                             R"(, "search": {"rotation_samples": 8}, "obstacles": [)";
    EXPECT_EQ(problemErrorOf(text + R"({"type": "box", "min": [9, 9, 1], "max": [10, 10, 2]}]})"),
              "p.json: field 'obstacles[0]': needs ports.u and ports.v along the coordinate axes (the template "
              "turns an axis-aligned box); use a mesh");
    EXPECT_EQ(problemErrorOf(text + R"(], "tissue": {"min": [-9, -9, 0], "max": [9, 9, 9]}})"),
              "p.json: field 'tissue': needs ports.u and ports.v along the coordinate axes (the template turns "
              "an axis-aligned box); use a mesh");
    // Along the axes (a permutation with signs) a box maps to a box exactly.
    const Problem axes = parseProblem(
        replaced(templateText(kTemplate), R"("search")",
                 R"("obstacles": [{"type": "box", "min": [20, 5, -20], "max": [21, 6, -19]}], "search")"),
        "p.json");
    const AlignedBox box = inSolverFrame(axes).boxes.at(0);
    EXPECT_EQ(box.min, Eigen::Vector3d(30, 29, 5));
    EXPECT_EQ(box.max, Eigen::Vector3d(31, 30, 6));
}

TEST(TemplatePorts, TheWriterWritesTheTemplateBack)
{
    const Problem p = parseProblem(templateText(kTemplate), "p.json");
    const Problem back = parseProblem(problemToJson(p), "written.json");
    EXPECT_EQ(back.portFrame.matrix(), p.portFrame.matrix());
    EXPECT_EQ(back.entryDirection, EntryDirection::Normal);
    EXPECT_EQ(back.ports.nx, 5u);
    EXPECT_EQ(back.ports.xMax, p.ports.xMax);
    EXPECT_EQ(back.ports.yMax, p.ports.yMax);
    EXPECT_EQ(back.targets, p.targets);
}

// A rigid motion of a whole problem (targets, spheres, ports) moves its plan with it: the
// damage is the same to round-off, and the placed plan replays in the placed world.
TEST(TemplatePorts, ARigidMotionMovesThePlanAndKeepsItsDamage)
{
    const Eigen::Isometry3d motion =
        Eigen::Translation3d(12.5, -40.25, 3.0) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    for (std::uint64_t seed : {3u, 8u, 21u})
    {
        Problem flat = randomProblem(testing_support::seededSpec(seed, 3, 3, 7, 36));
        flat.tissue.reset();  // a turned box is not a box (the validation refuses it)
        const Problem placed = movedBy(flat, motion);
        const Plan a = solveProblem(flat).plan, b = solveProblem(placed).plan;
        ASSERT_TRUE(a.feasible) << seed;
        ASSERT_TRUE(b.feasible) << seed;
        EXPECT_NEAR(b.tissueDamage, a.tissueDamage, 1e-9 * a.tissueDamage) << seed;
        EXPECT_LT((b.port - motion * a.port).norm(), 1e-9) << seed;
        const replay::Report report = testing_support::replayLibraryPlan(b, worldOf(placed));
        EXPECT_TRUE(report.ok) << seed << "\n" << report.summary();
        // The replay of the placed plan in the flat world fails: the frames really differ.
        EXPECT_FALSE(testing_support::replayLibraryPlan(b, worldOf(flat)).ok) << seed;
    }
}

// A template holds the needle along the normal: each target is reached from some hole by the
// shortest bounded-curvature path leaving along n; for one target the damage is the least of
// those over the holes, computed here by bisection.
TEST(TemplatePorts, TemplateHolesHoldTheNeedleAlongTheNormal)
{
    Problem one = parseProblem(templateText(kTemplate), "p.json");
    for (const Eigen::Vector3d &target : {Eigen::Vector3d(0.5, 12, -4.5), Eigen::Vector3d(-1.5, 24, -5.5)})
    {
        one.targets = {target};
        const Plan plan = solveProblem(one).plan;
        ASSERT_TRUE(plan.feasible) << plan.reason;
        double best = INFINITY;
        const Eigen::Vector3d n = one.portFrame.linear().col(2);
        for (std::size_t k = 0; k < one.ports.size(); ++k)
            best = std::min(best, csLengthAlongNormal(one.portFrame * one.ports.port(k), n, target, one.radius));
        EXPECT_NEAR(plan.tissueDamage, best, 1e-9 * best);
        EXPECT_LT((plan.insertionDirection - n).norm(), 1e-12);
        const replay::Report report = testing_support::replayLibraryPlan(plan, worldOf(one));
        EXPECT_TRUE(report.ok) << report.summary();
        EXPECT_LT(report.entryAngleDeg, 1e-6);
    }
    const Problem two = parseProblem(templateText(kTemplate), "p.json");
    const Plan plan = solveProblem(two).plan;
    ASSERT_TRUE(plan.feasible) << plan.reason;
    const replay::Report report = testing_support::replayLibraryPlan(plan, worldOf(two));
    EXPECT_TRUE(report.ok) << report.summary();
}

// A template whose every hole is blocked is a valid problem with no plan, and the reason says why.
TEST(TemplatePorts, ATemplateWhoseEveryHoleIsBlockedHasNoPlanAndSaysWhy)
{
    const std::string text = replaced(
        replaced(templateText(kTemplate), R"("search")",
                 R"("obstacles": [{"type": "sphere", "name": "bone", "center": [0, 0, 0], "radius": 20}], "search")"),
        R"([[0.5, 12, -4.5], [-1.5, 24, -5.5]])", "[[0.5, 40, -4.5]]");
    const Problem far = parseProblem(text, "p.json");
    const Plan plan = solveProblem(far).plan;
    ASSERT_FALSE(plan.feasible);
    EXPECT_NE(plan.reason.find("every candidate port lies in an obstacle"), std::string::npos) << plan.reason;
    EXPECT_NE(plan.reason.find("\"bone\""), std::string::npos) << plan.reason;
}

// A turned entry plane with free headings: search.refine moves the port within the plane's
// rectangle in (u, v) and the rotation, and the placed plan keeps the flat problem's damage,
// lies on the plane, is never worse than the grid's, and replays in the problem's frame.
TEST(TemplatePorts, TheRefinementRunsInATurnedEntryPlane)
{
    const Eigen::Isometry3d motion =
        Eigen::Translation3d(-3.0, 7.5, 2.0) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d(2, -1, 1).normalized());
    Problem flat = randomProblem(testing_support::seededSpec(5, 3, 2, 5, 24));
    flat.tissue.reset();
    flat.refine = true;
    const Problem placed = movedBy(flat, motion);
    const Solution a = solveProblem(flat, 2), b = solveProblem(placed, 2);
    ASSERT_TRUE(b.plan.feasible) << b.plan.reason;
    EXPECT_LE(b.plan.tissueDamage, b.gridPlan.tissueDamage);
    EXPECT_NEAR(b.plan.tissueDamage, a.plan.tissueDamage, 1e-9 * a.plan.tissueDamage);
    // On the plane through the origin's image, spanned by the turned u and v.
    const Eigen::Vector3d normal = motion.linear() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR((b.plan.port - motion * Eigen::Vector3d::Zero()).dot(normal), 0.0, 1e-9);
    const replay::Report report = testing_support::replayLibraryPlan(b.plan, worldOf(placed));
    EXPECT_TRUE(report.ok) << report.summary();
}
