// The plan the separate consumer project (examples/ompl_consumer, built against the installed
// package) wrote: it replays to every target and is the CLI's plan for Example 1.
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PlanChecks.h"

#include <gtest/gtest.h>

#include <fstream>

TEST(OmplConsumer, WroteTheCliPlanForExampleOneAndItReplays)
{
    std::ifstream in(NEEDLEPLAN_CONSUMER_PLAN);
    ASSERT_TRUE(in.good()) << "the consumer wrote no plan: " << NEEDLEPLAN_CONSUMER_PLAN;
    const nlohmann::json plan = nlohmann::json::parse(in);
    const std::string example = testing_support::examplePath("paper_example1.json");
    const replay::Report report = replay::replayPlan(plan, replay::worldFromProblemFile(example));
    EXPECT_TRUE(report.ok) << report.summary();
    const needleplan::Solution cli = needleplan::solveProblem(needleplan::readProblemFile(example), 2);
    EXPECT_EQ(plan, nlohmann::json::parse(needleplan::planToJson(cli.plan)));
    EXPECT_NEAR(plan.at("tissue_damage").get<double>(), cli.plan.tissueDamage, 1e-9);
}
