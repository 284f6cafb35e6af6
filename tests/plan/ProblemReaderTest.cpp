// The library's reader (the CLI battery in tests/cli covers the error messages end to end).
#include "needleplan/Limits.h"
#include "needleplan/plan/ProblemReader.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

using namespace needleplan;
using testing_support::examplePath;

TEST(ProblemReader, ReadsThePaperExamples)
{
    const Problem one = readProblemFile(examplePath("paper_example1.json"));
    EXPECT_EQ(one.radius, 1.5);
    ASSERT_EQ(one.targets.size(), 3u);
    EXPECT_EQ(one.targets[1], Eigen::Vector3d(0.4, 0.3, 1.4));
    EXPECT_EQ(one.ports.size(), 41u * 41u);
    EXPECT_EQ(one.ports.port(41 * 17 + 22), Eigen::Vector3d(0.55, 0.425, 0.0));
    EXPECT_EQ(one.rotationSamples, 271u);
    EXPECT_TRUE(one.reachabilityFilter);
    ASSERT_TRUE(one.tissue.has_value());
    EXPECT_TRUE(one.spheres.empty());
    ASSERT_TRUE(one.reference.has_value());
    EXPECT_EQ(one.reference->order, std::vector<int>({2, 1, 3}));

    const Problem two = readProblemFile(examplePath("paper_example2.json"));
    ASSERT_EQ(two.spheres.size(), 1u);
    EXPECT_EQ(two.spheres[0].radius, 0.15);
}

TEST(ProblemReader, TheWorkBudgetCountsTheFirstArcsOfEveryOrder)
{
    // The exhaustive search (automatic up to 5 targets) tries N first arcs per port and order:
    // 3 targets have 6 orders, 4 have 24, and branch and bound starts from the 12 (first,
    // second) pairs of 4. 1000 x 1000 ports: at most 2e9 first arcs.
    auto message = [](std::size_t targets, long long rotations, const std::string &search = "") {
        std::string points;
        for (std::size_t i = 0; i < targets; ++i)
            points += (i ? ", [0." : "[0.") + std::to_string(i + 1) + ", 0.5, 1]";
        const std::string text = R"({"needle": {"radius": 1}, "targets": [)" + points +
                                 R"(], "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [1000, 1000]},
            "search": {"rotation_samples": )" +
                                 std::to_string(rotations) + search + "}}";
        try
        {
            parseProblem(text, "p.json");
        }
        catch (const ProblemError &e)
        {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(3, 333), "no error");  // 6 x 1e6 x 333 = 1.998e9
    EXPECT_EQ(
        message(3, 334).rfind("p.json: field 'search.rotation_samples': the search would try 2004000000 first arcs", 0),
        0u);
    EXPECT_EQ(message(4, 83), "no error");  // 24 x 1e6 x 83 = 1.992e9
    EXPECT_EQ(
        message(4, 84).rfind("p.json: field 'search.rotation_samples': the search would try 2016000000 first arcs", 0),
        0u);
    EXPECT_EQ(message(4, 166, R"(, "order_search": "branch_and_bound")"), "no error");  // 12 pairs
    EXPECT_NE(message(4, 167, R"(, "order_search": "branch_and_bound")"), "no error");
}

TEST(ProblemReader, ErrorsNameTheField)
{
    const std::string base = R"("targets": [[0.5, 0.5, 1]], "ports": {"x": [0, 1], "y": [0, 1], "z": 0,
        "grid": [3, 3]}, "search": {"rotation_samples": 8})";
    auto message = [&](const std::string &needle) {
        try
        {
            parseProblem("{" + needle + ", " + base + "}", "p.json");
        }
        catch (const ProblemError &e)
        {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(R"("needle": {"radius": -1})"), "p.json: field 'needle.radius': must be > 0, not -1");
    EXPECT_EQ(message(R"("needle": {"radus": 1})"), "p.json: unknown field 'needle.radus'");
    EXPECT_EQ(message(R"("needle": {"radius": 1}, "limits": {"max_spins": 18446744073709551617})"),
              "p.json: field 'limits.max_spins': must be between 0 and " + std::to_string(limit::kMaxSpinsLimit) +
                  ", not 1.84467440737e+19");
    // A name is printed as written, but for what would break the one line: control characters and
    // the marks that reorder a terminal's line (here U+202E, right-to-left override), escaped.
    EXPECT_EQ(message("\"needle\": {\"r\\nx\u202ey\u00fc\": 1}"),
              "p.json: unknown field 'needle.r\\nx\\u202Ey\u00fc'");
    EXPECT_EQ(message(R"("needle": {})"), "p.json: missing field 'needle.radius'");
    // A value just beyond a limit is printed so that it is not the limit.
    EXPECT_EQ(message(R"("needle": {"radius": 1000000000001})"),
              "p.json: field 'needle.radius': must be within +-1e+12, not 1000000000001");
    EXPECT_EQ(message(R"("needle": {"radius": 1}, "limits": {"max_arc_angle_deg": 180.0000000001})"),
              "p.json: field 'limits.max_arc_angle_deg': must be at most 180 degrees, not 180.0000000001");
    EXPECT_EQ(message(R"("needle": {"radius": 1e999})"),
              "p.json: field 'needle.radius': must be a finite number (number overflow parsing '1e999')");
}
