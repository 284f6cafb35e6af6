#include "Punctures.h"

#include "needleplan/solver/PunctureSplit.h"

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace needleplan::detail
{
    namespace
    {
        /** One puncture's plans for a target subset, numbering the targets as the whole problem. */
        struct SubsetPlans
        {
            Plan plan, gridPlan, patternPlan;
        };

        /** Every target subset solved so far: its plans, or none when no puncture reaches it. */
        using SubsetPlanMap = std::map<TargetMask, std::optional<SubsetPlans>>;

        /** "target 3", with its label when the problem has labels. */
        std::string targetName(const Problem &problem, std::size_t i)
        {
            std::string name = "target " + std::to_string(i + 1);
            if (!problem.targetLabels.empty())
                name += " (" + problem.targetLabels[i] + ")";
            return name;
        }

        /** Why no split qualifies, naming a target that no puncture reaches even alone. */
        std::string noSplitReason(const Problem &problem, const std::function<bool(TargetMask)> &reachable)
        {
            std::string reason = "no split of the targets into at most " + std::to_string(problem.maxPunctures) +
                                 " punctures reaches every target";
            if (problem.limits.maxInsertionLength)
                reason += " within limits.max_insertion_length in total";
            for (std::size_t i = 0; i < problem.targets.size(); ++i)
                if (!reachable(TargetMask(1) << i))
                {
                    reason += "; no single puncture reaches " + targetName(problem, i) + " at all";
                    break;
                }
            return reason + ".";
        }

        /** The plans of \e split's punctures combined; the pattern's only if each puncture has one. */
        void combine(Solution &solution, const PunctureSplit &split, const SubsetPlanMap &solved)
        {
            std::vector<Plan> plans, gridPlans, patternPlans;
            for (TargetMask block : split.blocks)
            {
                const SubsetPlans &p = *solved.at(block);
                plans.push_back(p.plan);
                gridPlans.push_back(p.gridPlan);
                if (p.patternPlan.feasible)
                    patternPlans.push_back(p.patternPlan);
            }
            solution.plan = Plan::fromPunctures(std::move(plans));
            solution.gridPlan = Plan::fromPunctures(std::move(gridPlans));
            solution.patternPlan =
                patternPlans.size() == split.blocks.size()
                    ? Plan::fromPunctures(std::move(patternPlans))
                    : Plan::infeasible("some puncture's targets have no plan of the paper's pattern.");
        }
    }  // namespace

    void splitIntoPunctures(Solution &solution, const Problem &problem,
                            const std::function<Solution(const Problem &)> &searchOne)
    {
        const std::size_t n = problem.targets.size();
        const TargetMask all = TargetMask((std::uint64_t(1) << n) - 1);
        SubsetPlanMap solved;
        solved[all] = std::nullopt;  // the search of every target, just done, found no plan
        auto plansOf = [&](TargetMask mask) -> const std::optional<SubsetPlans> & {
            if (const auto known = solved.find(mask); known != solved.end())
                return known->second;
            Solution s = searchOne(subsetProblem(problem, mask));
            std::optional<SubsetPlans> plans;
            if (s.plan.feasible)
                plans = SubsetPlans{withOriginalTargets(std::move(s.plan), mask),
                                    withOriginalTargets(std::move(s.gridPlan), mask),
                                    withOriginalTargets(std::move(s.patternPlan), mask)};
            return solved.emplace(mask, std::move(plans)).first->second;
        };
        auto damage = [&](TargetMask mask) -> std::optional<double> {
            const std::optional<SubsetPlans> &plans = plansOf(mask);
            return plans ? std::optional<double>(plans->plan.tissueDamage) : std::nullopt;
        };
        const double maxTotal = problem.limits.maxInsertionLength.value_or(std::numeric_limits<double>::infinity());
        const std::optional<PunctureSplit> split = bestPunctureSplit(n, problem.maxPunctures, damage, maxTotal);
        if (split)
            return combine(solution, *split, solved);
        solution.plan = Plan::infeasible(
            noSplitReason(problem, [&](TargetMask mask) { return plansOf(mask).has_value(); }));
        solution.gridPlan = solution.patternPlan = solution.plan;
    }
}  // namespace needleplan::detail
