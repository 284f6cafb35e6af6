// The prostate biopsy example (examples/prostate_biopsy) measured in one run, for
// docs/results.md:
//  1. time: reading the problem (the organ meshes at their published resolution), planning
//     (solveProblem, what the command line does), and where the planning time goes: the
//     solver's searches (every core from one hole, then the subsets the exact split asks for)
//     redone on one thread with their collision checks timed, and the FCL trees' building;
//  2. needleplan's plan beside the clinical standard and beside independent curved insertions:
//     punctures, total inserted length, the needle's clearance to the urethra and to the rectum
//     (its wall, on the original meshes), and each one's planning time (the clearances' own
//     measurement not included):
//     - the clinical standard: one straight needle per core, from the hole nearest the core
//       along the template's normal to the core's depth, which misses the core by its lateral
//       offset from the hole (printed) and may cross an organ (said);
//     - independent curved insertions: each core by its own puncture, the best
//       bounded-curvature insertion from any hole (needleplan with that one target).
// Usage: prostate_biopsy_report [PROBLEM.json] [THREADS]
#include "needleplan/plan/PlanSampling.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/SolverFrame.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/SearchSettingsFor.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/solver/PunctureSplit.h"
#include "needleplan/validity/PathClearance.h"
#include "needleplan/validity/ProblemArcValidator.h"
#include "support/ProgramArguments.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

using namespace needleplan;

namespace
{
    using Clock = std::chrono::steady_clock;

    double secondsSince(Clock::time_point start)
    {
        return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /** An ArcValidator that adds up the time its checks take (one thread at a time is exact;
        with several it is CPU time). */
    class TimedValidator : public ArcValidator
    {
    public:
        explicit TimedValidator(std::shared_ptr<const ArcValidator> inner) : inner_(std::move(inner))
        {
        }
        bool isArcValid(const Arc &arc) const override
        {
            const auto start = Clock::now();
            const bool valid = inner_->isArcValid(arc);
            nanoseconds_ += (Clock::now() - start).count();
            return valid;
        }
        bool isSegmentValid(const Eigen::Vector3d &a, const Eigen::Vector3d &b) const override
        {
            const auto start = Clock::now();
            const bool valid = inner_->isSegmentValid(a, b);
            nanoseconds_ += (Clock::now() - start).count();
            return valid;
        }
        double seconds() const
        {
            return 1e-9 * double(nanoseconds_.load());
        }

    private:
        std::shared_ptr<const ArcValidator> inner_;
        mutable std::atomic<long long> nanoseconds_{0};
    };

    std::vector<Eigen::Vector3d> pathOf(const Plan &plan)
    {
        std::vector<Eigen::Vector3d> points;
        for (const TipFrame &f : sampleTipPath(plan, 0.25))
            points.push_back(f.position());
        return points;
    }

    /** One way of taking every core, as the table prints it. */
    struct Approach
    {
        std::string name;
        std::size_t punctures{0};
        double inserted{0.0};
        double urethra{std::numeric_limits<double>::infinity()};
        double rectum{std::numeric_limits<double>::infinity()};
        double seconds{0.0};
        std::string note;
    };

    /** The clearances that the table prints: the needle wall's to the urethra and the rectum. */
    void addPath(Approach &a, const ClearanceMeter &meter, const std::vector<Eigen::Vector3d> &path)
    {
        for (const ObstacleClearance &c : meter.of(path))
        {
            if (c.name == "urethra")
                a.urethra = std::min(a.urethra, c.clearance);
            if (c.name == "rectum")
                a.rectum = std::min(a.rectum, c.clearance);
        }
    }

    Approach needleplanPlan(const Problem &problem, unsigned threads)
    {
        Approach a;
        a.name = "needleplan, one plan";
        const auto start = Clock::now();
        const Plan plan = solveProblem(problem, threads).plan;
        a.seconds = secondsSince(start);
        if (!plan.feasible)
        {
            a.note = "no plan: " + plan.reason;
            return a;
        }
        a.punctures = std::size_t(plan.punctures);
        a.inserted = plan.tissueDamage;
        const ClearanceMeter meter(problem);  // each organ's FCL tree built once for every path
        for (const Plan *puncture : puncturesOf(plan))
            addPath(a, meter, pathOf(*puncture));
        return a;
    }

    /** Each core by its own best curved insertion (needleplan with that target alone). */
    Approach independentCurved(const Problem &problem, unsigned threads)
    {
        Approach a;
        a.name = "independent curved insertions";
        const ClearanceMeter meter(problem);
        for (std::size_t i = 0; i < problem.targets.size(); ++i)
        {
            Problem one = problem;
            one.targets = {problem.targets[i]};
            one.targetLabels.clear();
            const auto start = Clock::now();
            const Plan plan = solveProblem(one, threads).plan;
            a.seconds += secondsSince(start);
            if (!plan.feasible)
            {
                a.note += (a.note.empty() ? "unreachable: " : ", ") + problem.targetLabels.at(i);
                continue;
            }
            ++a.punctures;
            a.inserted += plan.tissueDamage;
            addPath(a, meter, pathOf(plan));
        }
        return a;
    }

    /** One straight template needle per core, from the nearest hole along the normal. */
    Approach clinicalStandard(const Problem &problem)
    {
        Approach a;
        a.name = "straight template needle per core";
        const auto start = Clock::now();
        const Problem solver = inSolverFrame(problem);
        const std::shared_ptr<const ArcValidator> validator = makeArcValidator(solver);
        double worstMiss = 0.0;
        std::string blocked;
        std::vector<std::vector<Eigen::Vector3d>> lines;
        for (std::size_t i = 0; i < solver.targets.size(); ++i)
        {
            const Eigen::Vector3d &t = solver.targets[i];
            std::size_t nearest = 0;
            for (std::size_t k = 1; k < solver.ports.size(); ++k)
                if ((solver.ports.port(k) - t).head<2>().norm() < (solver.ports.port(nearest) - t).head<2>().norm())
                    nearest = k;
            const Eigen::Vector3d hole = solver.ports.port(nearest);
            const Eigen::Vector3d end(hole.x(), hole.y(), t.z());
            worstMiss = std::max(worstMiss, (end - t).norm());
            if (!validator->isSegmentValid(hole, end))
                blocked += (blocked.empty() ? "" : ", ") + problem.targetLabels.at(i);
            ++a.punctures;
            a.inserted += end.z() - hole.z();
            lines.push_back({problem.portFrame * hole, problem.portFrame * end});
        }
        a.seconds = secondsSince(start);
        const ClearanceMeter meter(problem);
        for (const std::vector<Eigen::Vector3d> &line : lines)
            addPath(a, meter, line);
        char text[160];
        std::snprintf(text, sizeof text, "misses its core by up to %.2f mm", worstMiss);
        a.note = text + (blocked.empty() ? std::string() : "; crosses an organ's margin for " + blocked);
        return a;
    }

    /** Where the planning time goes: the solver's own work (the search of every core from one
        hole, then the single-puncture searches of the target subsets the exact split asks
        for) redone here on one thread with one timed validator, as solveProblem shares one. */
    void timeSplit(const Problem &problem)
    {
        const Problem solver = inSolverFrame(problem);
        const auto built = Clock::now();
        const TimedValidator validator(makeArcValidator(solver));
        const double building = secondsSince(built);
        std::size_t searches = 0;
        auto searchOf = [&](const Problem &subset) {
            ++searches;
            const MultiTargetSearch search(subset.radius, subset.targets, &validator, searchSettingsFor(subset, 1));
            return search.run(subset.ports);
        };
        const auto start = Clock::now();
        const std::size_t n = solver.targets.size();
        const TargetMask all = TargetMask((std::uint64_t(1) << n) - 1);
        const bool one = searchOf(solver).best.has_value();
        std::optional<PunctureSplit> split;
        if (!one)
            split = bestPunctureSplit(n, solver.maxPunctures, [&](TargetMask mask) -> std::optional<double> {
                if (mask == all)
                    return std::nullopt;  // just searched
                const SearchResult r = searchOf(subsetProblem(solver, mask));
                return r.best ? std::optional<double>(r.best->damage()) : std::nullopt;
            });
        const double total = secondsSince(start);
        std::printf("  FCL environments (the organs' bounding-volume trees): %.3f s\n", building);
        std::printf("  searches (one thread): %zu, %.3f s in all, of which collision checks %.3f s (%.0f %%) and "
                    "the rest (turning points, orders, bounds, the split) %.3f s; %s\n",
                    searches, total, validator.seconds(), 100.0 * validator.seconds() / total,
                    total - validator.seconds(),
                    one ? "one puncture" : split ? (std::to_string(split->blocks.size()) + " punctures").c_str()
                                                 : "no plan");
    }

    void printRow(const Approach &a)
    {
        std::printf("  %-36s %9zu %16.2f %14.2f %13.2f %9.3f  %s\n", a.name.c_str(), a.punctures, a.inserted,
                    a.urethra, a.rectum, a.seconds, a.note.c_str());
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("prostate_biopsy_report", argc, argv,
                                                           {"PROBLEM.json", "THREADS"});
    const std::string path =
        arguments.text(0, std::string(NEEDLEPLAN_SOURCE_DIR) + "/examples/prostate_biopsy/problem.json");
    const unsigned threads = unsigned(arguments.count(1, 2, 1));
    const auto start = Clock::now();
    const Problem problem = readProblemFile(path);
    const double reading = secondsSince(start);
    std::size_t triangles = 0;
    for (const MeshObstacle &m : problem.meshes)
        triangles += m.mesh.triangles.size();
    std::printf("prostate biopsy report: %s\n  %zu cores, %zu holes, %zu organ meshes (%zu triangles), R = %g, "
                "%u threads\n  reading the problem and its meshes: %.3f s\n",
                path.c_str(), problem.targets.size(), problem.ports.size(), problem.meshes.size(), triangles,
                problem.radius, threads, reading);
    timeSplit(problem);

    std::printf("\n  %-36s %9s %16s %14s %13s %9s\n", "approach", "punctures", "inserted (mm)", "urethra (mm)",
                "rectum (mm)", "time (s)");
    printRow(needleplanPlan(problem, threads));
    printRow(independentCurved(problem, threads));
    printRow(clinicalStandard(problem));
    std::printf("\n  the needle's radius of curvature against the punctures it needs (the same cores and holes):\n"
                "  %10s %9s %16s %9s\n", "R (mm)", "punctures", "inserted (mm)", "time (s)");
    for (const double radius : {30.0, 50.0, 80.0})  // 20 mm takes minutes (docs/results.md)
    {
        Problem other = problem;
        other.radius = radius;
        const auto solving = Clock::now();
        const Plan plan = solveProblem(other, threads).plan;
        const double seconds = secondsSince(solving);
        if (plan.feasible)
            std::printf("  %10.0f %9d %16.2f %9.3f\n", radius, plan.punctures, plan.tissueDamage, seconds);
        else
            std::printf("  %10.0f %9s %16s %9.3f  %s\n", radius, "-", "-", seconds, plan.reason.c_str());
    }
    std::printf("\n  urethra, rectum: the least distance from the needle's wall (radius %.3f mm) to the organ's "
                "surface along the path (sampled every 0.25 mm; ClearanceMeter, FCL on the meshes as read)\n",
                0.5 * problem.needleDiameter);
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("prostate_biopsy_report", argc, argv, run);
}
