#include "needleplan/plan/Plan.h"

namespace needleplan
{
    Plan Plan::fromChain(const InsertionChain &chain)
    {
        Plan plan;
        plan.feasible = true;
        const Arc &first = chain.arcs.front();
        plan.radius = first.radius;
        plan.port = chain.port;
        plan.insertionDirection = first.e2;
        plan.bevelDirection = -first.e1;
        plan.punctures = 1;
        for (std::size_t k = 0; k < chain.arcs.size(); ++k)
        {
            const Arc &arc = chain.arcs[k];
            if (k > 0)
            {
                const Arc &previous = chain.arcs[k - 1];
                const double back = previous.radius * (previous.angle - chain.turnParams[k - 1]);
                plan.steps.push_back({PlanStep::Action::Retract, back, 0});
                plan.steps.push_back({PlanStep::Action::Spin, chain.spins[k - 1], 0});
                plan.retractionLength += back;
                ++plan.turns;
            }
            const int target = chain.order[k] + 1;
            plan.steps.push_back({PlanStep::Action::Insert, arc.length(), target});
            plan.order.push_back(target);
            plan.tissueDamage += arc.length();
        }
        return plan;
    }

    Plan Plan::infeasible(const std::string &reason)
    {
        Plan plan;
        plan.reason = reason;
        return plan;
    }
}  // namespace needleplan
