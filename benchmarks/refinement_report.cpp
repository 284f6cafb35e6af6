// The continuous optimum (docs/results.md): on Example 1 and a seeded battery of 2 to 5 targets
// with and without obstacles, the damage of the grid search (N12 rotations), the grid with 3600
// rotations, the old coordinate descent (refineChain), the new refinement (refineGridOptimum)
// and the certificate's lower bound on the continuous optimum (ContinuousBound.h), each with its
// time. One thread throughout, so the times compare.
// Usage: refinement_report [seeds per row, default 2] [certificate cells, default 20000]
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/RandomProblem.h"
#include "needleplan/search/ContinuousBound.h"
#include "needleplan/search/Refinement.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/ProgramArguments.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace needleplan;

namespace
{
    using Clock = std::chrono::steady_clock;

    double secondsSince(Clock::time_point start)
    {
        return std::chrono::duration<double>(Clock::now() - start).count();
    }

    double damageOf(const std::optional<InsertionChain> &chain)
    {
        return chain ? chain->damage() : std::numeric_limits<double>::quiet_NaN();
    }

    void report(const std::string &name, const Problem &problem, std::size_t cells)
    {
        const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
        const MultiTargetSearch search(problem.radius, problem.targets, validator.get(), searchSettingsFor(problem, 1));
        Clock::time_point start = Clock::now();
        const SearchResult grid = search.run(problem.ports);
        const double gridTime = secondsSince(start);
        if (!grid.best)
        {
            std::printf("| %-22s | no plan on the grid |\n", name.c_str());
            return;
        }
        Problem fine = problem;
        fine.rotationSamples = 3600;
        const MultiTargetSearch fineSearch(fine.radius, fine.targets, validator.get(), searchSettingsFor(fine, 1));
        start = Clock::now();
        const SearchResult fineGrid = fineSearch.run(fine.ports);
        const double fineTime = secondsSince(start);
        start = Clock::now();
        const Refinement descent = refineChain(search, *grid.best, problem.ports);
        const double descentTime = secondsSince(start);
        RefinementSettings settings;
        settings.certificateCells = 0;
        start = Clock::now();
        const Refinement refined = refineGridOptimum(search, grid, problem.ports, settings);
        const double refineTime = secondsSince(start);
        ContinuousBoundSettings budget;
        budget.maxCells = cells;
        start = Clock::now();
        const ContinuousBound bound =
            continuousLowerBound(problem.radius, problem.targets, problem.ports, refined.refinedDamage, budget);
        const double boundTime = secondsSince(start);
        const double gap = 100.0 * (refined.refinedDamage - bound.lowerBound) / bound.lowerBound;
        std::printf("| %-22s | %.5f (%.2f s) | %.5f (%.1f s) | %.5f (%.2f s) | %.5f (%.2f s) | %.5f (%.2f s%s) "
                    "| %.1f %% |\n",
                    name.c_str(), grid.best->damage(), gridTime, damageOf(fineGrid.best), fineTime,
                    descent.refinedDamage, descentTime, refined.refinedDamage, refineTime, bound.lowerBound, boundTime,
                    bound.closed ? ", closed" : "", gap);
        std::fflush(stdout);
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("refinement_report", argc, argv,
                                                           {"SEEDS", "CERTIFICATE_CELLS"});
    const int seeds = int(arguments.count(0, 2, 0));
    const std::size_t cells = std::size_t(arguments.count(1, 20000, 1));
    std::printf("| problem | grid | grid, 3600 rotations | coordinate descent | refinement | certificate "
                "(lower bound) | refinement within |\n|---|---|---|---|---|---|---|\n");
    report("Example 1", readProblemFile(NEEDLEPLAN_EXAMPLE1), cells);
    for (std::size_t targets = 2; targets <= 5; ++targets)
        for (std::size_t spheres : {0, 3})
            for (int seed = 1; seed <= seeds; ++seed)
            {
                RandomProblemSpec spec;
                spec.seed = std::uint64_t(1000 * targets + 10 * spheres + seed);
                spec.targets = targets;
                spec.spheres = spheres;
                spec.rotationSamples = 36;
                const std::string name = std::to_string(targets) + " targets, " + std::to_string(spheres) +
                                         " spheres, seed " + std::to_string(spec.seed);
                report(name, randomProblem(spec), cells);
            }
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("refinement_report", argc, argv, run);
}
