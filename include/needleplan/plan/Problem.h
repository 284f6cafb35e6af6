#ifndef NEEDLEPLAN_PLAN_PROBLEM_H
#define NEEDLEPLAN_PLAN_PROBLEM_H

#include "needleplan/Limits.h"
#include "needleplan/geometry/Shapes.h"
#include "needleplan/geometry/TriangleMesh.h"
#include "needleplan/plan/ClinicalLimits.h"
#include "needleplan/plan/PortGrid.h"
#include "needleplan/plan/PublishedReference.h"
#include "needleplan/plan/CoordinateSystem.h"
#include "needleplan/search/SearchSettings.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief What any obstacle may carry besides its shape (docs/format.md, "obstacles"). */
    struct ObstacleTraits
    {
        /** \brief Label shown in messages beside the obstacle's place; empty: none. */
        std::string name;
        /** \brief Extra margin (>= 0) the needle keeps from this obstacle only, on top of its
            radius and limits.min_clearance (obstacleMargin()). */
        double clearance{0.0};
    };

    /** \brief A triangle mesh obstacle and the file it came from. */
    struct MeshObstacle
    {
        /** \brief The file, as resolved against the problem file's directory. */
        std::string file;
        /** \brief Its triangles in the problem's coordinates (the selection, scaled and
            transformed); closed for a solid: every edge shared by two. */
        TriangleMesh mesh;
        /** \brief The file's meshes or nodes it is made of; empty: all. */
        std::vector<std::string> meshes;
        /** \brief Scale s applied to the file's coordinates before the transform. */
        double scale{1.0};
        /** \brief Affine transform T into the problem's coordinates: p = T (s p_file). */
        Eigen::Matrix4d transform{Eigen::Matrix4d::Identity()};
        /** \brief Solid (its inside blocks too) or shell (only its triangles block). */
        MeshSurface surface{MeshSurface::Solid};
        /** \brief Its name and clearance. */
        ObstacleTraits traits;
    };

    /** \brief A multi-target insertion problem (docs/format.md, "Problem"), as the reader
        gives it or as built in code; validateProblem() (ProblemValidation.h) checks it. The
        defaults are the file format's for its optional fields (Limits.h, namespace defaults),
        the same as SearchSettings' and the OMPL planner's. */
    struct Problem
    {
        /** \brief Radius of curvature R of the needle's arc. */
        double radius{1.0};
        /** \brief How the needle may bend: the paper's arcs of radius R, or any curvature up to 1/R. */
        Steering steering{Steering::ConstantCurvature};
        /** \brief Targets, numbered from 1 in this order in plans. */
        std::vector<Eigen::Vector3d> targets;
        /** \brief The targets' labels (from a 3D Slicer markups file), one per target, or empty:
            plans and the summary then name targets by label too. */
        std::vector<std::string> targetLabels;
        /** \brief The markups file the targets were read from (resolved against the problem
            file's directory), or empty: the targets were given as points. */
        std::string targetsFile;
        /** \brief The patient coordinate system of the problem's coordinates (the top-level
            "frame"): markups are converted into it, and Slicer files are written in it. */
        CoordinateSystem coordinateSystem{CoordinateSystem::RAS};
        /** \brief Candidate ports on the skin, in the solver's frame (below). */
        PortGrid ports;
        /** \brief Places the solver's frame in the problem's coordinates: a port p of \e ports
            is at portFrame * p, the skin normal (the solver's +z) is portFrame.linear() * z.
            Identity for the x/y/z form of ports; for a template (origin, u, v) it is
            [u v u x v] with the origin as translation. Targets, obstacles and the tissue box are
            in the problem's coordinates; inSolverFrame() (SolverFrame.h) maps them. */
        Eigen::Isometry3d portFrame{Eigen::Isometry3d::Identity()};
        /** \brief Whether the first insertion is free or held along the skin normal (a template). */
        EntryDirection entryDirection{EntryDirection::Free};
        /** \brief N12: first arcs tried per port and order. */
        unsigned rotationSamples{defaults::kRotationSamples};
        /** \brief Whether the reachability tori pre-filter is on (never changes a result). */
        bool reachabilityFilter{defaults::kReachabilityFilter};
        /** \brief Whether later arcs may start on any arc the needle can retract to (a tree of
            arcs, never worse than the paper's pattern, which is solved too). */
        bool treeOfArcs{defaults::kTreeOfArcs};
        /** \brief The target-order search; unset means automatic (orderSearchFor in
            SearchSettings.h: exhaustive up to 5 targets, branch and bound up to 8, beam beyond). */
        std::optional<OrderSearch> orderSearch;
        /** \brief Partial chains the beam search keeps per depth. */
        unsigned beamWidth{defaults::kBeamWidth};
        /** \brief Intermediate turns allowed per target (0: single arcs, the paper's plan). */
        unsigned intermediateTurns{defaults::kIntermediateTurns};
        /** \brief Waypoints per side of each waypoint plane (intermediateWaypoints in ProblemSolver.h). */
        unsigned intermediateGrid{defaults::kIntermediateGrid};
        /** \brief First arcs per port and waypoint before an intermediate turn. */
        unsigned intermediateRotations{defaults::kIntermediateRotations};
        /** \brief Depths (z) of the waypoint planes; empty: automatic (each obstacle's centre, as
            the paper's plane, or half way to the shallowest target without obstacles). */
        std::vector<double> intermediateDepths;
        /** \brief Most skin punctures (search.max_punctures): the plan uses the fewest that
            reach every target, then the least total damage (PunctureSplit.h). */
        unsigned maxPunctures{defaults::kMaxPunctures};
        /** \brief Optional tissue box the whole path must stay inside. */
        std::optional<AlignedBox> tissue;
        /** \brief Spherical obstacles. */
        std::vector<Sphere> spheres;
        /** \brief The spheres' names and clearances, in their order; missing entries (a shorter
            list, empty when no sphere has either) are the defaults, extra ones are ignored
            (traitsAt()). */
        std::vector<ObstacleTraits> sphereTraits;
        /** \brief Axis-aligned box obstacles. */
        std::vector<AlignedBox> boxes;
        /** \brief The boxes' names and clearances, as sphereTraits. */
        std::vector<ObstacleTraits> boxTraits;
        /** \brief Triangle mesh obstacles. */
        std::vector<MeshObstacle> meshes;
        /** \brief Needle diameter (0: the centre line only); obstacles must clear the whole needle. */
        double needleDiameter{0.0};
        /** \brief Collision tolerance: the chained capsules that check an arc against boxes and
            meshes may flag an arc whose true clearance is below this (never miss a collision).
            0 means the default, limit::kDefaultCollisionTolerance R (1e-3 R). */
        double collisionTolerance{0.0};
        /** \brief Whether the grid's best plan is refined off the grid (port and first-arc rotation). */
        bool refine{defaults::kRefine};
        /** \brief Clinical limits the plan must respect. */
        ClinicalLimits limits;
        /** \brief Published values to print beside the result (optional, display only). */
        std::optional<PublishedReference> reference;
    };

    /** \brief Entry \e i of a parallel traits list (Problem::sphereTraits, boxTraits), the
        defaults past its end. */
    inline const ObstacleTraits &traitsAt(const std::vector<ObstacleTraits> &traits, std::size_t i)
    {
        static const ObstacleTraits standard;
        return i < traits.size() ? traits[i] : standard;
    }

    /** \brief The one rule for how far the needle's centre line must stay from an obstacle with
        \e traits: the needle's radius, plus \e minClearance (limits.min_clearance, 0 if unset),
        plus the obstacle's own clearance. */
    inline double obstacleMargin(const Problem &problem, const ObstacleTraits &traits, double minClearance)
    {
        // The obstacle's clearance is added last, so that without one the margin is bit for
        // bit the problem-wide one.
        return 0.5 * problem.needleDiameter + minClearance + traits.clearance;
    }
}  // namespace needleplan

#endif
