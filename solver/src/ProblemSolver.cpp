#include "needleplan/solver/ProblemSolver.h"

#include "InfeasibilityReason.h"
#include "Punctures.h"
#include "SolveProgress.h"

#include "needleplan/plan/SolverFrame.h"

namespace needleplan
{
    namespace
    {
        /** \e insertions, found in the solver's frame, in the problem's coordinates. */
        void placePorts(IndependentInsertions &insertions, const Eigen::Isometry3d &portFrame)
        {
            for (SingleInsertion &single : insertions.insertions)
                single.port = portFrame * single.port;
        }

        /** The plans and baselines of \e solution in the problem's coordinates, the plans with
            the problem's target labels; the search's maps and chains stay in the solver's frame,
            where the port grid is. */
        void placeSolution(Solution &solution, const Problem &placed)
        {
            for (Plan *plan : {&solution.plan, &solution.gridPlan, &solution.patternPlan})
                if (plan->feasible)
                {
                    plan->targetLabels = placed.targetLabels;
                    for (Plan &puncture : plan->puncturePlans)
                        puncture.targetLabels = placed.targetLabels;
                }
            const Eigen::Isometry3d &portFrame = placed.portFrame;
            if (isIdentityFrame(portFrame))
                return;
            for (Plan *plan : {&solution.plan, &solution.gridPlan, &solution.patternPlan})
                *plan = inProblemFrame(std::move(*plan), portFrame);
            placePorts(solution.flexibleBaseline, portFrame);
            placePorts(solution.straightBaseline, portFrame);
        }

        /** One puncture for every target of \e problem (in its solver frame), without the
            baselines: the search, its refinement and the paper's pattern. Without \e explain an
            infeasible plan has no reason: explaining costs searches, which a target subset of
            several punctures does not need. */
        Solution searchOnePuncture(const Problem &problem, const ArcValidator *validator, unsigned threads,
                                   detail::SolveProgress &work, bool explain)
        {
            const SearchSettings base = searchSettingsFor(problem, threads);
            SearchSettings settings = base;
            settings.progress = [&work](std::size_t done, std::size_t) { work.searched(done); };
            settings.alsoPattern = true;  // printed beside the tree of arcs
            const MultiTargetSearch search(problem.radius, problem.targets, validator, settings);

            Solution solution;
            work.expect(problem.ports.size());
            solution.search = search.run(problem.ports);
            work.endSearch(problem.ports.size(), problem.ports.size());
            solution.plan = solution.search.best ? Plan::fromChain(*solution.search.best)
                          : explain               ? Plan::infeasible(detail::infeasibilityReason(problem, base, work))
                                                  : Plan::infeasible("");
            solution.gridPlan = solution.patternPlan = solution.plan;
            if (problem.refine && solution.search.best)
            {
                RefinementSettings refinement;
                refinement.threads = threads;
                const Refinement refined = refineGridOptimum(search, solution.search, problem.ports, refinement);
                solution.plan = Plan::fromChain(refined.chain);
                if (refined.certified)
                    solution.certificate = ContinuousBound{refined.lowerBound, refined.boundCells, refined.boundClosed};
            }
            if ((problem.treeOfArcs || problem.intermediateTurns > 0) && solution.plan.feasible)
                solution.patternPlan = solution.search.bestPattern
                                           ? Plan::fromChain(*solution.search.bestPattern)
                                           : Plan::infeasible(detail::noPatternReason(settings, *solution.search.best));
            return solution;
        }
    }  // namespace

    Solution solveProblem(const Problem &placed, unsigned threads,
                          std::function<void(std::size_t, std::size_t)> progress)
    {
        checkProblem(placed);
        const Problem problem = inSolverFrame(placed);
        const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
        detail::SolveProgress work(std::move(progress));
        // One target cannot be split: its plan and reason are those of one puncture.
        const bool several = problem.maxPunctures > 1 && problem.targets.size() > 1;
        Solution solution = searchOnePuncture(problem, validator.get(), threads, work, !several);
        if (several && !solution.plan.feasible)
            detail::splitIntoPunctures(solution, problem, [&](const Problem &subset) {
                return searchOnePuncture(subset, validator.get(), threads, work, false);
            });
        solution.flexibleBaseline = independentFlexibleInsertions(problem.radius, problem.targets, problem.ports,
                                                                  problem.rotationSamples, validator.get());
        solution.straightBaseline = independentStraightInsertions(problem.targets, problem.ports, validator.get());
        placeSolution(solution, placed);
        work.finish();
        return solution;
    }
}  // namespace needleplan
