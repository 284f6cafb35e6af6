// The paper's convergence test (its Fig. 12 and Eq. (21)): the minimum tissue damage map D of
// Example 1 on an 11 x 11 port grid for N12 = 21, 31, ..., 361, its norm ||D|| and the error
// ||D - D*|| / ||D*|| against D* at N12 = 361 (Frobenius norms; a port infeasible at either
// resolution is left out and counted). Prints a table and writes it as CSV for
// scripts/plot_convergence.py.
// Usage: convergence_study [OUT.csv] [pattern|tree]
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/solver/ProblemSolver.h"
#include "support/ProgramArguments.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace needleplan;

namespace
{
    std::vector<double> minimumMap(Problem problem, unsigned samples)
    {
        problem.rotationSamples = samples;
        const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
        const MultiTargetSearch search(problem.radius, problem.targets, validator.get(), settingsFor(problem, 0));
        return search.run(problem.ports).maps.minimum;
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("convergence_study", argc, argv,
                                                           {"OUT.csv", "pattern|tree"});
    const std::string out = arguments.text(0, "convergence.csv");
    const std::string search = arguments.text(1, "pattern");
    if (search != "pattern" && search != "tree")
        throw std::invalid_argument("the search must be 'pattern' or 'tree', not '" + search + "'");
    const bool tree = search == "tree";
    Problem problem = readProblemFile(NEEDLEPLAN_EXAMPLE1);
    problem.ports.nx = problem.ports.ny = 11;
    problem.treeOfArcs = tree;
    const std::vector<double> reference = minimumMap(problem, 361);
    std::ofstream csv(out);
    csv << "n12,norm,error,ports_left_out\n";
    std::printf("Example 1, 11 x 11 ports, %s; D* at N12 = 361\n\n  %-6s %12s %14s %10s\n",
                tree ? "tree of arcs" : "the paper's pattern", "N12", "||D||", "error (21)", "left out");
    for (unsigned n = 21; n <= 361; n += 10)
    {
        const std::vector<double> map = minimumMap(problem, n);
        double norm = 0.0, diff = 0.0, ref = 0.0;
        int leftOut = 0;
        for (std::size_t p = 0; p < map.size(); ++p)
        {
            if (!std::isfinite(map[p]) || !std::isfinite(reference[p]))
            {
                ++leftOut;
                continue;
            }
            norm += map[p] * map[p];
            diff += (map[p] - reference[p]) * (map[p] - reference[p]);
            ref += reference[p] * reference[p];
        }
        const double error = std::sqrt(diff) / std::sqrt(ref);
        std::printf("  %-6u %12.6f %14.3e %10d\n", n, std::sqrt(norm), error, leftOut);
        csv << n << "," << std::sqrt(norm) << "," << error << "," << leftOut << "\n";
    }
    std::printf("\nwritten: %s\n", out.c_str());
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("convergence_study", argc, argv, run);
}
