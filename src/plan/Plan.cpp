#include "needleplan/plan/Plan.h"

#include "needleplan/geometry/Angles.h"

#include <algorithm>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        /** Where the tip is on the channel: the chain's arc \e current, at parameter \e offset
            (radians along the arc, beyond its angle on its straight piece). */
        struct ChannelPosition
        {
            int current{0};
            double offset{0.0};
        };

        /** The parameter of the end of \e a's straight piece (its arc's end without one). */
        double endParam(const ChainArc &a)
        {
            return a.arc.angle + a.straight / a.arc.radius;
        }

        /** How far along \e a's straight piece parameter \e u lies (0 before it). */
        double alongStraight(const ChainArc &a, double u)
        {
            if (u <= a.arc.angle)
                return 0.0;
            return u >= endParam(a) ? a.straight : (u - a.arc.angle) * a.arc.radius;
        }

        /** The spin that undoes \e spin, in (-pi, pi]: its opposite, exactly (docs/format.md);
            wrapToPi() would pass it through [0, 2 pi) and lose its last bits. */
        double spinBack(double spin)
        {
            const double back = -spin;
            return back > -kPi && back <= kPi ? back : wrapToPi(back);
        }
    }  // namespace

    Plan Plan::fromChain(const InsertionChain &chain)
    {
        Plan plan;
        plan.feasible = true;
        const Arc &first = chain.arcs.front().arc;
        plan.radius = first.radius;
        plan.port = chain.port;
        plan.insertionDirection = first.e2;
        plan.bevelDirection = -first.e1;
        plan.punctures = 1;
        auto retract = [&plan](double length, std::optional<double> curvature) {
            plan.steps.push_back({PlanStep::Action::Retract, length, 0, curvature});
            plan.retractionLength += length;
        };
        // Back along arc \e on from parameter \e from to \e to: its straight piece first (one
        // step), then its arc (one step; always one when the arc alone is involved).
        auto retractAlong = [&retract](const ChainArc &on, double from, double to) {
            if (from > on.arc.angle && on.straight > 0.0)
            {
                retract(alongStraight(on, from) - alongStraight(on, std::max(to, on.arc.angle)), 0.0);
                if (to >= on.arc.angle)
                    return;
                from = on.arc.angle;
            }
            retract(on.arc.radius * std::max(0.0, from - to), std::nullopt);
        };
        auto spin = [&plan](double angle) {
            plan.steps.push_back({PlanStep::Action::Spin, angle, 0, std::nullopt});
            ++plan.turns;
        };
        ChannelPosition tip{0, endParam(chain.arcs.front())};
        for (std::size_t k = 0; k < chain.arcs.size(); ++k)
        {
            const ChainArc &next = chain.arcs[k];
            if (k > 0)
            {
                // Back along the channel to the turning point: each arc between is retracted
                // to its start, where its spin is undone, until the arc the turning point is on.
                while (tip.current != next.startsOn)
                {
                    if (tip.current <= 0)
                        throw std::logic_error("Plan::fromChain: an arc starts on an arc the needle cannot retract to");
                    const ChainArc &on = chain.arcs[std::size_t(tip.current)];
                    retractAlong(on, tip.offset, 0.0);
                    spin(spinBack(on.spin));
                    tip = {on.startsOn, on.turnParam};
                }
                if (next.turnParam > tip.offset + 1e-12)
                    throw std::logic_error(
                        "Plan::fromChain: a turning point lies beyond where the needle can retract to");
                const ChainArc &on = chain.arcs[std::size_t(tip.current)];
                // An intermediate turn spins where the arc ends: nothing to retract.
                const bool atIntermediateTurn = on.target < 0 && next.turnParam >= tip.offset;
                if (!atIntermediateTurn)
                    retractAlong(on, tip.offset, next.turnParam);
                spin(next.spin);
            }
            const int target = next.target + 1;  // 0: an intermediate turn, no target
            // With bounded curvature an arc then a straight piece: one insertion, two steps.
            if (next.arc.angle > 0.0 || next.straight == 0.0)
                plan.steps.push_back(
                    {PlanStep::Action::Insert, next.arc.length(), next.straight > 0.0 ? 0 : target, std::nullopt});
            if (next.straight > 0.0)
                plan.steps.push_back({PlanStep::Action::Insert, next.straight, target, 0.0});
            if (target > 0)
                plan.order.push_back(target);
            plan.tissueDamage += next.arc.length() + next.straight;
            tip = {int(k), endParam(next)};
        }
        // Retraction after the last target is not part of the plan.
        return plan;
    }

    Plan Plan::fromPunctures(std::vector<Plan> punctures)
    {
        if (punctures.size() == 1)
            return std::move(punctures.front());
        Plan plan;
        plan.feasible = true;
        plan.radius = punctures.front().radius;
        plan.punctures = int(punctures.size());
        for (const Plan &p : punctures)
        {
            if (!p.feasible || p.punctures != 1)
                throw std::logic_error("Plan::fromPunctures: each puncture needs a feasible one-puncture plan");
            plan.order.insert(plan.order.end(), p.order.begin(), p.order.end());
            plan.tissueDamage += p.tissueDamage;
            plan.retractionLength += p.retractionLength;
            plan.turns += p.turns;
        }
        plan.targetLabels = punctures.front().targetLabels;
        plan.puncturePlans = std::move(punctures);
        return plan;
    }

    Plan Plan::infeasible(const std::string &reason)
    {
        Plan plan;
        plan.reason = reason;
        return plan;
    }
}  // namespace needleplan
