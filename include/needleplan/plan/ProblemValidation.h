#ifndef NEEDLEPLAN_PLAN_PROBLEM_VALIDATION_H
#define NEEDLEPLAN_PLAN_PROBLEM_VALIDATION_H

#include "needleplan/plan/Problem.h"

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief Raised for a problem that cannot be used, read from a file or built in code;
        what() is one line naming the field ("field 'targets[1] (0.4, 0.3, 1.4)': lies inside
        obstacles[0]"), prefixed by the file's name when the reader raised it. */
    class ProblemError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** \brief What the errors of validateProblem() call a problem's obstacles. A problem built
        in code has no file order, so by default its obstacles are "spheres[i]", "boxes[i]" and
        "meshes[i]"; the reader gives their place in the file ("obstacles[k]"). An empty list
        means the default. */
    struct ObstacleFields
    {
        std::vector<std::string> spheres;
        std::vector<std::string> boxes;
        std::vector<std::string> meshes;
    };

    /** \brief The one validation of a Problem, used by the file reader, by checkProblem() and
        solveProblem() for problems built in code and by applyProblem(): throws ProblemError
        naming the field (with the paths of the file format, docs/format.md) for anything the
        search cannot use. It checks, in this order:
        - the needle: a finite radius within limit::kMaxMagnitude and at least
          limit::kMinRadius, a diameter >= 0 below the radius;
        - the targets (validateTargets());
        - the port grid: finite ranges, not inverted, counts from 1 to limit::kMaxPorts that
          agree with their ranges (1 exactly for an empty range), at most limit::kMaxPorts ports;
          a rigid, finite port frame (portFrame); the rectangle's corners within
          limit::kMaxOffsetInRadii R of the origin;
        - the search settings: each within its limit (Limits.h), intermediate depths below the
          skin, a collision tolerance (0: the default) from limit::kMinCollisionTolerance R to
          limit::kMaxCollisionTolerance R;
        - the tissue box: finite, min strictly below max;
        - every target above the skin plane (along a template's normal), inside the tissue box;
        - the obstacles: at most limit::kMaxObstacles; spheres with finite centres and radii
          > 0, boxes with min strictly below max, meshes with a scale > 0 and an affine,
          invertible transform, closed if solid; clearances >= 0; no target inside a solid one,
          within an obstacle's clearance of it or on a shell (messages add an obstacle's name,
          ObstacleTraits, to its field: obstacles[3] "urethra");
        - a template's combinations: "normal" entry with bounded curvature only and without
          refinement, boxes and the tissue box only under a frame that permutes the axes;
        - the clinical limits: lengths > 0, angles > 0 and at most 180 degrees;
        - the display-only reference: finite numbers, target numbers from 1 to
          limit::kMaxTargets;
        - the work budget: at most limit::kMaxFirstArcs first arcs, and as many arcs towards
          waypoints with intermediate turns. */
    void validateProblem(const Problem &problem, const ObstacleFields &names = {});

    /** \brief The checks on the targets alone, for callers that have no Problem (the OMPL
        planner, whose goal holds them): 1 to limit::kMaxTargets targets, at most as many as
        \e orderSearch takes (unset: automatic, which takes them all), finite coordinates within
        limit::kMaxMagnitude and within limit::kMaxOffsetInRadii * \e radius of the origin, no
        two within limit::kCoincidenceTolerance * \e radius. Throws
        ProblemError naming "targets", "targets[i][k]", "targets[i] (x, y, z)" or
        "search.order_search". validateProblem() calls it. */
    void validateTargets(const std::vector<Eigen::Vector3d> &targets, double radius,
                         std::optional<OrderSearch> orderSearch = std::nullopt);

    /** \brief The checks on a port grid alone (the OMPL planner's port region): finite
        ranges with min <= max, 1 to limit::kMaxPorts ports in all, a count of 1 exactly for an
        empty range. Throws ProblemError naming "ports.x", "ports.y", "ports.z" or
        "ports.grid[k]". validateProblem() calls it. */
    void validatePorts(const PortGrid &ports);

    /** \brief The most targets \e search takes: limit::kMaxExhaustiveTargets,
        limit::kMaxBranchAndBoundTargets or limit::kMaxTargets. */
    std::size_t maxTargetsFor(OrderSearch search);
}  // namespace needleplan

#endif
