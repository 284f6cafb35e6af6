#include "InfeasibilityReason.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/CsPath.h"
#include "needleplan/plan/ObstacleAt.h"
#include "needleplan/validity/ProblemArcValidator.h"

#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/PortSweep.h"
#include "needleplan/search/SearchSettingsFor.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <vector>

namespace needleplan::detail
{
    namespace
    {
        /** One clinical limit of a problem on its own, with its name in the file format. */
        struct LimitAlone
        {
            const char *name;
            ClinicalLimits limits;
        };

        /** The limits set in \e all, each alone, in the order the reasons name them. */
        std::vector<LimitAlone> eachLimit(const ClinicalLimits &all)
        {
            std::vector<LimitAlone> each;
            auto only = [&each](const char *name, auto member, const auto &value) {
                if (!value)
                    return;
                ClinicalLimits one;
                one.*member = value;
                each.push_back({name, one});
            };
            only("limits.max_arc_angle_deg", &ClinicalLimits::maxArcAngleDeg, all.maxArcAngleDeg);
            only("limits.max_entry_angle_deg", &ClinicalLimits::maxEntryAngleDeg, all.maxEntryAngleDeg);
            only("limits.max_depth", &ClinicalLimits::maxDepth, all.maxDepth);
            only("limits.max_insertion_length", &ClinicalLimits::maxInsertionLength, all.maxInsertionLength);
            only("limits.max_spins", &ClinicalLimits::maxSpins, all.maxSpins);
            only("limits.min_clearance", &ClinicalLimits::minClearance, all.minClearance);
            return each;
        }

        /** True if some port of \e problem has a plan under \e settings and \e validator. The
            ports are searched as by MultiTargetSearch::run (each alone, coarse to fine) until
            the first plan: whether one exists does not depend on which ports were searched
            before it, so the answer is the full search's, and only a search without a plan
            visits every port. Its ports are reported to \e progress, which expects them. */
        bool anyPlan(const Problem &problem, const ArcValidator *validator, const SearchSettings &settings,
                     SolveProgress &progress)
        {
            const MultiTargetSearch search(problem.radius, problem.targets, validator, settings);
            std::vector<Eigen::Vector3d> ports(problem.ports.size());
            for (std::size_t p = 0; p < ports.size(); ++p)
                ports[p] = problem.ports.port(p);
            PortSweep sweep(search, std::move(ports));
            std::atomic<bool> found{false};
            sweep.advance(
                settings.threads, [&found] { return found.load(); },
                [&found, &progress](std::size_t searched, std::size_t, double best) {
                    if (std::isfinite(best))
                        found = true;
                    progress.searched(searched);
                });
            progress.endSearch(sweep.searched(), sweep.ports().size());
            return found || sweep.bestPort().has_value();
        }

        /** Why the search finds no plan when it finds plans without the limits (the limits named). */
        std::string limitsReason(const std::vector<std::string> &binding)
        {
            std::string names;
            for (const std::string &n : binding)
                names += (names.empty() ? "" : ", ") + n;
            return binding.empty() ? "the search finds plans, but none that meets the clinical limits together; each "
                                     "alone can be met."
                                   : "the search finds plans, but none that meets " + names +
                                         (binding.size() > 1 ? " (each alone)." : ".");
        }

        /** How a first insertion from a port fares towards a target, the limits aside, by the
            search's rule for its first insertions (CandidateTree's roots). A template's heading
            comes with bounded curvature only (validateProblem). */
        enum class FirstInsertion
        {
            Reaches,
            InsideHornTorus,  // from a fixed heading: nearer than the circles of radius R tangent to it
            Beyond2R,         // constant curvature: the chord is longer than 2R
            Straight2RBelow,  // constant curvature: a vertical chord of exactly 2R (a half circle along the skin)
            PastAHalfTurn     // from a fixed heading: the arc would turn half a circle or more
        };

        FirstInsertion firstInsertion(const Problem &problem, const SearchSettings &settings,
                                      const Eigen::Vector3d &port, const Eigen::Vector3d &target)
        {
            const double radius = problem.radius;
            if (settings.entryHeading)
            {
                const Eigen::Vector3d &heading = *settings.entryHeading;
                const CsPath path = shortestCsPath(TipFrame(port, heading, heading.unitOrthogonal()), target, radius);
                if (!path.reachable)
                    return FirstInsertion::InsideHornTorus;
                return path.arc.angle < kPi ? FirstInsertion::Reaches : FirstInsertion::PastAHalfTurn;
            }
            // Bounded curvature goes straight along the chord; with intermediate turns a first
            // arc aimed at a waypoint may end anywhere.
            if (settings.steering == Steering::BoundedCurvature || settings.maxIntermediateTurns > 0)
                return FirstInsertion::Reaches;
            // A chord of exactly 2R is spanned by half circles that leave the port across it:
            // some enter the tissue unless the chord is vertical.
            const Eigen::Vector3d chord = target - port;
            const double span = chord.norm(), reach = 2.0 * radius;
            if (span < reach || (span == reach && chord.head<2>().norm() > 0.0))
                return FirstInsertion::Reaches;
            return span == reach ? FirstInsertion::Straight2RBelow : FirstInsertion::Beyond2R;
        }

        /** Why no first insertion reaches any target from any port, when each answer of
            firstInsertion() is in \e seen (a bit per FirstInsertion). */
        std::string noFirstInsertionReason(const Problem &problem, unsigned seen)
        {
            const auto only = [seen](FirstInsertion a) { return seen == 1u << unsigned(a); };
            if (only(FirstInsertion::InsideHornTorus))
                return "at every port every target lies inside the horn torus about the template's heading (nearer "
                       "than the circles of radius R tangent to it), so no insertion along that heading reaches one.";
            const unsigned beyond = 1u << unsigned(FirstInsertion::Beyond2R);
            const unsigned below = 1u << unsigned(FirstInsertion::Straight2RBelow);
            if ((seen & ~(beyond | below)) == 0)
            {
                std::ostringstream out;
                out << "every target is farther than 2R = " << 2.0 * problem.radius << " from every port"
                    << ((seen & below) != 0 ? " or exactly 2R straight below it (where the only arcs, half circles, "
                                              "leave the port along the skin)"
                                            : "")
                    << ", so no first arc of the needle reaches any of them.";
                return out.str();
            }
            return "no insertion along the template's heading reaches a target from any port: each lies inside the "
                   "horn torus about the heading, or more than half a turn away.";
        }
    }  // namespace

    std::string infeasibilityReason(const Problem &problem, SearchSettings settings, SolveProgress &progress)
    {
        settings.alsoPattern = false;
        settings.progress = {};
        if (problem.limits.any())
        {
            const std::vector<LimitAlone> each = eachLimit(problem.limits);
            // A problem's only limit, alone, is the problem itself: just searched, without a plan.
            const std::size_t searchesAlone = each.size() > 1 ? each.size() : 0;
            const std::size_t ports = problem.ports.size();
            progress.expect(ports * (1 + searchesAlone));
            const std::shared_ptr<const ArcValidator> thin = makeArcValidator(problem, 0.0);
            SearchSettings unlimited = settings;
            unlimited.limits = SearchLimits{};
            if (anyPlan(problem, thin.get(), unlimited, progress))
            {
                std::vector<std::string> binding;
                if (searchesAlone == 0)
                    binding.push_back(each.front().name);
                for (std::size_t i = 0; i < searchesAlone; ++i)
                {
                    const ClinicalLimits &one = each[i].limits;
                    SearchSettings alone = settings;
                    alone.limits = searchLimitsFor(one, problem.ports.z);
                    const std::shared_ptr<const ArcValidator> validator =
                        one.minClearance ? makeArcValidator(problem, *one.minClearance) : thin;
                    if (!anyPlan(problem, validator.get(), alone, progress))
                        binding.push_back(each[i].name);
                }
                return limitsReason(binding);
            }
            progress.drop(ports * searchesAlone);
        }
        std::string blocker;
        bool everyPortBlocked = true;
        for (std::size_t p = 0; p < problem.ports.size() && everyPortBlocked; ++p)
        {
            const std::string at = obstacleAt(problem, problem.ports.port(p));
            everyPortBlocked = !at.empty();
            blocker = blocker.empty() ? at : blocker;
        }
        if (everyPortBlocked)
            return "every candidate port lies in an obstacle or outside the tissue (the first is in " + blocker +
                   "), so the needle cannot enter.";
        // Later targets are reached from turning points, so only the first insertion must
        // reach its target from a port directly.
        unsigned seen = 0;
        for (const Eigen::Vector3d &target : problem.targets)
            for (std::size_t p = 0; p < problem.ports.size(); ++p)
            {
                const FirstInsertion first = firstInsertion(problem, settings, problem.ports.port(p), target);
                if (first == FirstInsertion::Reaches)
                    return settings.orderSearch == OrderSearch::Beam
                               ? "the beam search (a heuristic: search.beam_width " +
                                     std::to_string(problem.beamWidth) +
                                     ") found no plan; a wider beam may find one, or none may exist."
                               : "no port and target order admits the insertion pattern: for every first arc "
                                 "some target has no turning point, or every candidate path leaves the tissue "
                                 "or touches an obstacle.";
                seen |= 1u << unsigned(first);
            }
        return noFirstInsertionReason(problem, seen);
    }

    std::string noPatternReason(const SearchSettings &settings, const InsertionChain &best)
    {
        const std::string found = best.intermediateTurns() > 0 ? "a plan with intermediate turns" : "a tree of arcs";
        return settings.orderSearch == OrderSearch::Beam
                   ? "the beam search found no plan in the paper's pattern (single arcs, each from the one "
                     "before); it found " + found + "."
                   : "no plan in the paper's pattern (single arcs, each from the one before); " + found + " exists.";
    }
}  // namespace needleplan::detail
