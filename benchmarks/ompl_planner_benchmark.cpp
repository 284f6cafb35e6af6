// Times Example 1 searched by the library's own search (the tree of arcs, with the exact
// analytic validity checks the CLI uses) and by MultiTargetInsertionPlanner through the OMPL
// API (the same search, its arcs checked through a SpaceInformation with an all-valid checker,
// sampled at OMPL's default resolution), in one run, and prints the times and their ratio.
// Usage: ompl_planner_benchmark [REPEATS]
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleStateSpace.h"
#include "support/ProgramArguments.h"

#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

using namespace needleplan;
namespace ob = ompl::base;

namespace
{
    double median(std::vector<double> v)
    {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    }

    double timed(const std::function<void()> &work)
    {
        const auto start = std::chrono::steady_clock::now();
        work();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    /** One solve through the OMPL API; returns the tissue damage. */
    double solveThroughOmpl(const Problem &problem, unsigned threads)
    {
        auto si = std::make_shared<ob::SpaceInformation>(makeNeedleStateSpace(problem));
        si->setStateValidityChecker([](const ob::State *) { return true; });
        si->setup();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        MultiTargetInsertionPlanner planner(si);
        planner.setProblemDefinition(pdef);
        applyProblem(problem, *pdef, planner);
        planner.setThreads(threads);
        planner.solve(600.0);
        return planner.getPlan().tissueDamage;
    }
}  // namespace

static int run(int argc, char **argv)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const benchmark_support::PositionalArguments arguments("ompl_planner_benchmark", argc, argv, {"REPEATS"});
    const int repeats = int(arguments.count(0, 3, 1));
    const Problem problem = readProblemFile(NEEDLEPLAN_EXAMPLE1);
    std::printf("Example 1, full map; median of %d runs\n\n  %-34s %-8s %10s %14s\n", repeats, "solver", "threads",
                "seconds", "tissue damage");
    for (unsigned threads : {1u, 2u})
    {
        std::vector<double> library, ompl;
        double libraryDamage = 0.0, omplDamage = 0.0;
        for (int r = 0; r < repeats; ++r)
        {
            library.push_back(timed([&] {
                const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
                const MultiTargetSearch search(problem.radius, problem.targets, validator.get(),
                                               settingsFor(problem, threads));
                libraryDamage = search.run(problem.ports).best->damage();
            }));
            ompl.push_back(timed([&] { omplDamage = solveThroughOmpl(problem, threads); }));
        }
        std::printf("  %-34s %-8u %10.4f %14.9f\n", "library search (as in the CLI)", threads, median(library),
                    libraryDamage);
        std::printf("  %-34s %-8u %10.4f %14.9f\n", "MultiTargetInsertionPlanner (OMPL)", threads, median(ompl),
                    omplDamage);
        std::printf("  ratio OMPL / library: %.2fx; same damage: %s\n\n", median(ompl) / median(library),
                    omplDamage == libraryDamage ? "yes" : "NO");
    }
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("ompl_planner_benchmark", argc, argv, run);
}
