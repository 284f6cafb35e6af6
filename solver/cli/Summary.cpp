#include "Summary.h"

#include "needleplan/plan/PlanSampling.h"
#include "needleplan/validity/PathClearance.h"

#include "needleplan/geometry/Angles.h"

#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace needleplan
{
    namespace
    {
        std::string fixed(double v, int digits)
        {
            std::ostringstream out;
            out << std::fixed << std::setprecision(digits) << v;
            return out.str();
        }

        std::string tuple(const std::vector<double> &values, int digits)
        {
            std::string s = "(";
            for (std::size_t i = 0; i < values.size(); ++i)
                s += (i ? ", " : "") + fixed(values[i], digits);
            return s + ")";
        }

        std::string tuple(const Eigen::Vector3d &v, int digits)
        {
            return tuple(std::vector<double>{v.x(), v.y(), v.z()}, digits);
        }

        std::string orderText(const std::vector<int> &order)
        {
            std::string s;
            for (int t : order)
                s += (s.empty() ? "" : "-") + std::to_string(t);
            return s;
        }

        /** "2-1-3", followed by the targets' labels when the problem has them: "2-1-3 (b, a, c)". */
        std::string orderText(const std::vector<int> &order, const std::vector<std::string> &labels)
        {
            std::string named;
            for (int t : order)
                if (t >= 1 && std::size_t(t) <= labels.size())
                    named += (named.empty() ? "" : ", ") + labels[std::size_t(t) - 1];
            return orderText(order) + (named.empty() ? "" : " (" + named + ")");
        }

        /** The value at \e k of an optional list, formatted, or empty. */
        std::string listAt(const std::vector<double> &values, std::size_t k, int digits)
        {
            return k < values.size() ? fixed(values[k], digits) : "";
        }

        class Table
        {
        public:
            explicit Table(std::ostream &out, bool withReference) : out_(out), withReference_(withReference)
            {
            }
            void row(const std::string &name, const std::string &ours, const std::string &theirs = "")
            {
                out_ << "  ";
                column(name);
                column(ours);
                if (withReference_)
                    out_ << theirs;
                out_ << "\n";
            }

        private:
            /** \e text in a column of kWidth; a longer text still keeps a space after it. */
            void column(const std::string &text)
            {
                out_ << std::left << std::setw(kWidth) << text << (text.size() < std::size_t(kWidth) ? "" : " ");
            }

            static constexpr int kWidth = 30;
            std::ostream &out_;
            bool withReference_;
        };

        void printBaseline(std::ostream &out, const char *name, const IndependentInsertions &baseline,
                           const std::optional<double> &published)
        {
            out << "  " << std::left << std::setw(38) << name;
            if (baseline.feasible())
                out << std::setw(12) << fixed(baseline.total(), 5) << baseline.punctures() << " punctures";
            else
                out << "some target unreachable";
            if (published)
                out << "   (paper " << fixed(*published, 2) << ")";
            out << "\n";
        }

        /** Where insert step \e k goes: " (target 2)", " (arc, then straight)" for the first piece
            of a bounded-curvature insertion, or " (to a turn)" before an intermediate turn. */
        std::string insertGoal(const Plan &plan, std::size_t k)
        {
            const PlanStep &step = plan.steps[k];
            if (step.reachesTarget > 0)
                return " (target " + std::to_string(step.reachesTarget) + ")";
            const bool continues = k + 1 < plan.steps.size() && plan.steps[k + 1].action == PlanStep::Action::Insert;
            return continues ? " (arc, then straight)" : " (to a turn)";
        }

        /** The tree-of-arcs plan (the one written to the plan file) against the pattern's. */
        void printTree(std::ostream &out, const Problem &problem, const Plan &tree, const Plan &pattern)
        {
            if (problem.intermediateTurns > 0)
                out << "\nBest plan (" << (problem.treeOfArcs ? "a tree of arcs, " : "")
                    << "up to " << problem.intermediateTurns << " intermediate turn"
                    << (problem.intermediateTurns > 1 ? "s" : "") << " per target):\n";
            else
                out << "\nTree of arcs (turning points on any arc the needle can retract to):\n";
            if (!tree.feasible)
                return void(out << "  no plan\n");
            out << "  order " << orderText(tree.order, problem.targetLabels) << ", port " << tuple(tree.port, 4)
                << ", tissue damage " << fixed(tree.tissueDamage, 5) << ", " << tree.turns << " spins";
            if (tree.tissueDamage < pattern.tissueDamage)
                out << " (" << fixed(100.0 * (tree.tissueDamage / pattern.tissueDamage - 1.0), 2)
                    << " % against the paper's pattern)";
            else
                out << " (the paper's pattern is already optimal)";
            out << "\n";
        }

        /** The paper's baselines: one insertion per target, flexible and straight. */
        void printBaselines(std::ostream &out, const Solution &solution, const PublishedReference &ref)
        {
            out << "\nOne puncture per target (the paper's Fig. 11):\n";
            printBaseline(out, "independent flexible insertions", solution.flexibleBaseline, ref.independentFlexible);
            printBaseline(out, "independent straight insertions", solution.straightBaseline, ref.independentStraight);
        }

        /** A plan of several punctures (search.max_punctures): each puncture's port, order and
            damage, then the totals. */
        void printPunctures(std::ostream &out, const Plan &plan)
        {
            out << plan.punctures << " punctures (no single puncture reaches every target):\n";
            for (std::size_t k = 0; k < plan.puncturePlans.size(); ++k)
            {
                const Plan &p = plan.puncturePlans[k];
                out << "  puncture " << k + 1 << ": port " << tuple(p.port, 4) << ", order "
                    << orderText(p.order, plan.targetLabels)
                    << ", tissue damage " << fixed(p.tissueDamage, 5) << ", " << p.turns << " spins\n";
            }
            out << "  total tissue damage " << fixed(plan.tissueDamage, 5) << ", retraction "
                << fixed(plan.retractionLength, 5) << ", " << plan.turns << " spins\n";
        }
    }  // namespace

    namespace
    {
        /** The plan's clearance to each obstacle by name, beside what the problem asks of it. */
        void printClearances(std::ostream &out, const Problem &problem, const Plan &plan)
        {
            if (problem.spheres.size() + problem.boxes.size() + problem.meshes.size() == 0)
                return;
            const ClearanceMeter meter(problem);  // each obstacle's tree built once for every puncture
            std::vector<ObstacleClearance> least;
            for (const Plan *puncture : puncturesOf(plan))
            {
                std::vector<Eigen::Vector3d> path;
                for (const TipFrame &f : sampleTipPath(*puncture, plan.radius / 200.0))
                    path.push_back(f.position());
                const std::vector<ObstacleClearance> these = meter.of(path);
                if (least.empty())
                    least = these;
                for (std::size_t k = 0; k < these.size(); ++k)
                    least[k].clearance = std::min(least[k].clearance, these[k].clearance);
            }
            out << "\nClearance of the needle's wall to each obstacle (along the plan's sampled path"
                << (plan.punctures > 1 ? "s" : "") << "):\n";
            for (const ObstacleClearance &c : least)
                out << "  " << std::left << std::setw(34) << c.name << std::right << " " << fixed(c.clearance, 4)
                    << (c.required > 0.0 ? "  (at least " + fixed(c.required, 4) + ")" : std::string()) << "\n";
        }
    }  // namespace

    void printSummary(std::ostream &out, const Problem &problem, const Solution &solution)
    {
        // The table is the paper's pattern, comparable with Table I; the tree of arcs follows.
        if (!solution.patternPlan.feasible && solution.plan.feasible)
            out << "The paper's pattern: " << solution.patternPlan.reason << "\n";
        const Plan &plan = solution.patternPlan.feasible ? solution.patternPlan : solution.plan;
        const PublishedReference ref = problem.reference.value_or(PublishedReference{});
        const bool withReference = problem.reference.has_value();
        if (!plan.feasible)
        {
            out << "No plan: " << plan.reason << "\n";
            return;
        }
        if (solution.plan.punctures > 1)
        {
            printPunctures(out, solution.plan);
            printBaselines(out, solution, ref);
            return printClearances(out, problem, solution.plan);
        }
        Table table(out, withReference);
        table.row("quantity", "needleplan", withReference ? (ref.source.empty() ? "published" : ref.source) : "");
        table.row("optimal target order", orderText(plan.order, plan.targetLabels), orderText(ref.order));
        table.row("optimal port", tuple(plan.port, 4), ref.port.empty() ? "" : tuple(ref.port, 4));
        table.row("insertion direction", tuple(plan.insertionDirection, 3),
                  ref.insertionDirection.empty() ? "" : tuple(ref.insertionDirection, 2));
        std::size_t insertion = 0, retraction = 0, spin = 0;
        for (std::size_t k = 0; k < plan.steps.size(); ++k)
        {
            const PlanStep &step = plan.steps[k];
            switch (step.action)
            {
                case PlanStep::Action::Insert:
                    table.row("insertion " + std::to_string(insertion + 1) + insertGoal(plan, k),
                              fixed(step.value, 5), listAt(ref.insertions, insertion, 5));
                    ++insertion;
                    break;
                case PlanStep::Action::Retract:
                    table.row("retraction " + std::to_string(retraction + 1), fixed(step.value, 5),
                              listAt(ref.retractions, retraction, 5));
                    ++retraction;
                    break;
                case PlanStep::Action::Spin:
                    table.row("turning angle " + std::to_string(spin + 1) + " (deg, signed)",
                              fixed(toDegrees(step.value), 2), listAt(ref.turnAnglesDeg, spin, 2));
                    ++spin;
                    break;
            }
        }
        table.row("total tissue damage", fixed(plan.tissueDamage, 5),
                  ref.tissueDamage ? fixed(*ref.tissueDamage, 4) : "");
        table.row("total retraction", fixed(plan.retractionLength, 5));
        table.row("spins / punctures", std::to_string(plan.turns) + " / " + std::to_string(plan.punctures));
        if ((problem.treeOfArcs || problem.intermediateTurns > 0) && solution.patternPlan.feasible)
            printTree(out, problem, solution.gridPlan, plan);
        if (problem.refine && solution.plan.feasible)
            out << "\nContinuous refinement of the port and the first-arc rotation (the plan file):\n  grid "
                << fixed(solution.gridPlan.tissueDamage, 6) << " at " << tuple(solution.gridPlan.port, 4)
                << " -> refined " << fixed(solution.plan.tissueDamage, 6) << " at " << tuple(solution.plan.port, 4)
                << "\n";
        const bool certified = solution.certificate && solution.certificate->lowerBound > 0.0;
        if (problem.refine && solution.plan.feasible && certified)
        {
            // The certificate bounds the optimum from below, so the gap over it bounds how far
            // above the continuous optimum the plan can be.
            const ContinuousBound &bound = *solution.certificate;
            const double gap = 100.0 * (solution.plan.tissueDamage - bound.lowerBound) / bound.lowerBound;
            out << "  certificate: no plan from the port rectangle, at any rotation, in any order has damage "
                   "below "
                << fixed(bound.lowerBound, 6) << " (" << bound.cells << " cells" << (bound.closed ? ", closed" : "")
                << "): within " << fixed(gap, 2) << " % of the continuous optimum\n";
        }
        printBaselines(out, solution, ref);
        printClearances(out, problem, solution.plan);
    }
}  // namespace needleplan
