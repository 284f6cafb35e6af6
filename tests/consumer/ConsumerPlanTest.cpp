// The plan the separate consumer project (examples/ompl_consumer, built against the installed
// package, planning through SimpleSetup) wrote: it replays to every target and is the CLI's plan
// for Example 1; the path it simplified with OMPL still replays, with the plan's damage.
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/PathReplay.h"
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

TEST(OmplConsumer, ItsSimplifiedPathStillReachesEveryTargetWithTheSameDamage)
{
    std::ifstream plan(NEEDLEPLAN_CONSUMER_PLAN), in(NEEDLEPLAN_CONSUMER_PATH);
    ASSERT_TRUE(plan.good() && in.good()) << "the consumer wrote no plan or path";
    const nlohmann::json document = nlohmann::json::parse(plan);
    std::vector<testing_support::Pose> poses;
    testing_support::Pose pose;
    while (in >> pose.p.x() >> pose.p.y() >> pose.p.z() >> pose.t.x() >> pose.t.y() >> pose.t.z() >> pose.b.x() >>
           pose.b.y() >> pose.b.z())
        poses.push_back(pose);
    ASSERT_GE(poses.size(), 2u);
    const needleplan::Problem problem =
        needleplan::readProblemFile(testing_support::examplePath("paper_example1.json"));
    std::vector<Eigen::Vector3d> ordered;
    for (int target : document.at("order").get<std::vector<int>>())
        ordered.push_back(problem.targets[std::size_t(target - 1)]);
    const testing_support::PathReport report =
        testing_support::replayPath(poses, problem.radius, ordered, problem.tissue->min, problem.tissue->max);
    EXPECT_TRUE(report.ok) << report.failures;
    EXPECT_NEAR(report.inserted, document.at("tissue_damage").get<double>(), 1e-9);
}
