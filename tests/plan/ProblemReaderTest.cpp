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
    EXPECT_EQ(message(R"("needle": {"radius": 1e999})"),
              "p.json: field 'needle.radius': must be a finite number (number overflow parsing '1e999')");
}
