#include "needleplan/plan/ProblemValidation.h"

#include "FieldChecks.h"
#include "needleplan/Limits.h"
#include "needleplan/plan/SolverFrame.h"

#include <nlohmann/json.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace needleplan
{
    namespace detail
    {
        std::string formatNumber(double v)
        {
            std::ostringstream out;
            out.precision(12);
            out << (v == 0.0 ? 0.0 : v);  // -0 (a literal such as -1e-400) is 0
            return out.str();
        }

        std::string formatBeyondLimit(double v)
        {
            std::string text = formatNumber(v);
            for (int digits = 13; digits <= 17 && std::isfinite(v) && std::strtod(text.c_str(), nullptr) != v; ++digits)
            {
                std::ostringstream out;
                out.precision(digits);
                out << v;
                text = out.str();
            }
            return text;
        }

        std::string formatPoint(const Eigen::Vector3d &p)
        {
            return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
        }

        void failField(const std::string &path, const std::string &what)
        {
            throw ProblemError("field '" + path + "': " + what);
        }

        void checkNumber(const std::string &path, double v)
        {
            if (!std::isfinite(v))
                failField(path, "must be a finite number");
            if (std::abs(v) > limit::kMaxMagnitude)
                failField(path,
                          "must be within +-" + formatNumber(limit::kMaxMagnitude) + ", not " + formatBeyondLimit(v));
        }

        void checkPositive(const std::string &path, double v)
        {
            checkNumber(path, v);
            if (!(v > 0.0))
                failField(path, "must be > 0, not " + formatNumber(v));
        }

        void checkInteger(const std::string &path, long long v, long long lo, long long hi)
        {
            if (v < lo || v > hi)
                failField(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                                    std::to_string(v));
        }

        void checkInteger(const std::string &path, unsigned long long v, long long lo, long long hi)
        {
            if (v > (unsigned long long)hi)
                failField(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                                    std::to_string(v));
            checkInteger(path, (long long)v, lo, hi);
        }

        void checkEntries(const std::string &path, std::size_t n, std::size_t lo, std::size_t hi)
        {
            if (n >= lo && n <= hi)
                return;
            if (lo == hi)
                failField(path, "must have " + std::to_string(lo) + " entries, not " + std::to_string(n));
            failField(path, "must have " + std::to_string(lo) + " to " + std::to_string(hi) + " entries, not " +
                                std::to_string(n));
        }

        void checkNonNegative(const std::string &path, double v)
        {
            checkNumber(path, v);
            if (v < 0.0)
                failField(path, "must be >= 0, not " + formatNumber(v));
        }

        void checkTransform(const std::string &path, const Eigen::Matrix4d &transform)
        {
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c)
                    checkNumber(path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", transform(r, c));
            if (transform.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0))
                failField(path + "[3]", "must be [0, 0, 0, 1] (an affine transform)");
            // Singular relative to the matrix's size, so that millimetres and metres agree.
            const Eigen::Matrix3d linear = transform.topLeftCorner<3, 3>();
            if (!(std::abs(linear.determinant()) > 1e-12 * std::pow(linear.norm(), 3)))
                failField(path, "must be invertible (its 3x3 part is singular)");
        }

        std::string quoted(const std::string &name)
        {
            // A name built in code may not be UTF-8: replace what is not rather than throw.
            return nlohmann::json(name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        }
    }  // namespace detail

    namespace
    {
        using detail::checkEntries;
        using detail::checkInteger;
        using detail::checkNonNegative;
        using detail::checkNumber;
        using detail::checkPositive;
        using detail::failField;
        using detail::formatNumber;
        using detail::formatPoint;

        std::string indexed(const std::string &path, std::size_t i)
        {
            return path + "[" + std::to_string(i) + "]";
        }

        void checkPoint(const std::string &path, const Eigen::Vector3d &p)
        {
            for (int k = 0; k < 3; ++k)
                checkNumber(indexed(path, std::size_t(k)), p[k]);
        }

        void checkNumbers(const std::string &path, const std::vector<double> &values)
        {
            for (std::size_t i = 0; i < values.size(); ++i)
                checkNumber(indexed(path, i), values[i]);
        }

        /** A box of the file (the tissue, a box obstacle): finite corners, min below max. */
        void checkBox(const std::string &path, const AlignedBox &box)
        {
            checkPoint(path + ".min", box.min);
            checkPoint(path + ".max", box.max);
            for (int i = 0; i < 3; ++i)
                if (!(box.min[i] < box.max[i]))
                    failField(path, "'min' must be below 'max' in every coordinate");
        }

        /** A range of the port grid: finite, not inverted. */
        void checkPortRange(const char *name, double lo, double hi)
        {
            const std::string range = std::string("ports.") + name;
            checkNumber(range + "[0]", lo);
            checkNumber(range + "[1]", hi);
            if (lo > hi)
                failField(range, "inverted range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
        }

        /** A count of the port grid: 1 to limit::kMaxPorts, 1 exactly for an empty range. */
        void checkPortCount(const char *name, double lo, double hi, std::size_t count, std::size_t axis)
        {
            const std::string range = std::string("ports.") + name;
            const std::string grid = indexed("ports.grid", axis);
            checkInteger(grid, (unsigned long long)count, 1, (long long)limit::kMaxPorts);
            const bool point = lo == hi;
            if (count == 1 && !point)
                failField(grid, "a count of 1 needs " + range + " to have equal ends");
            if (count > 1 && point)
                failField(grid, range + " is an empty range, so its count must be 1");
        }

        void checkPorts(const PortGrid &g)
        {
            checkPortRange("x", g.xMin, g.xMax);
            checkPortRange("y", g.yMin, g.yMax);
            checkNumber("ports.z", g.z);
            checkPortCount("x", g.xMin, g.xMax, g.nx, 0);
            checkPortCount("y", g.yMin, g.yMax, g.ny, 1);
            if (g.size() > limit::kMaxPorts)  // each count is at most kMaxPorts: no overflow
                failField("ports.grid", "at most " + std::to_string(limit::kMaxPorts) + " ports, not " +
                                            std::to_string(g.size()));
        }

        void checkSearch(const Problem &p)
        {
            checkInteger("search.rotation_samples", (unsigned long long)p.rotationSamples, 1,
                         limit::kMaxRotationSamples);
            checkInteger("search.intermediate_turns", (unsigned long long)p.intermediateTurns, 0,
                         limit::kMaxIntermediateTurns);
            checkInteger("search.intermediate_grid", (unsigned long long)p.intermediateGrid, 1,
                         limit::kMaxIntermediateGrid);
            checkInteger("search.intermediate_rotations", (unsigned long long)p.intermediateRotations, 1,
                         limit::kMaxIntermediateRotations);
            if (!p.intermediateDepths.empty())  // empty: automatic
            {
                const std::string depths = "search.intermediate_depths";
                checkEntries(depths, p.intermediateDepths.size(), 1, limit::kMaxIntermediateDepths);
                checkNumbers(depths, p.intermediateDepths);
                // In the solver's frame, where a template's plane is z = 0 (its form has no ports.z).
                for (std::size_t i = 0; i < p.intermediateDepths.size(); ++i)
                    if (!(p.intermediateDepths[i] > p.ports.z))
                        failField(indexed(depths, i),
                                  "must lie below the skin plane (z > " + formatNumber(p.ports.z) + ")");
            }
            checkInteger("search.beam_width", (unsigned long long)p.beamWidth, 1, limit::kMaxBeamWidth);
            checkInteger("search.max_punctures", (unsigned long long)p.maxPunctures, 1, limit::kMaxPunctures);
            if (p.collisionTolerance != 0.0)  // 0: the default, limit::kDefaultCollisionTolerance R
            {
                const std::string tolerance = "search.collision_tolerance";
                checkPositive(tolerance, p.collisionTolerance);
                const double lo = limit::kMinCollisionTolerance * p.radius;
                const double hi = limit::kMaxCollisionTolerance * p.radius;
                static_assert(limit::kMinCollisionTolerance == 1e-6 && limit::kMaxCollisionTolerance == 0.1,
                              "the message below spells the range out");
                if (p.collisionTolerance > hi || p.collisionTolerance < lo)
                    failField(tolerance, "must be between 1e-6 R and R / 10 (" + formatNumber(lo) + " to " +
                                             formatNumber(hi) + ")");
            }
        }

        /** "targets[i] (x, y, z)": the target and where it is, as errors name a target. */
        std::string targetField(const Problem &p, std::size_t i)
        {
            return indexed("targets", i) + " " + formatPoint(p.targets[i]);
        }

        /** Fails unless every coordinate of \e point lies within limit::kMaxOffsetInRadii R of
            the origin. */
        void checkNearOrigin(const std::string &path, const Eigen::Vector3d &point, double radius)
        {
            const double offset = point.cwiseAbs().maxCoeff() / radius;
            if (offset > limit::kMaxOffsetInRadii)
                failField(path, "lies " + formatNumber(offset) + " R from the origin, more than the limit of " +
                                    formatNumber(limit::kMaxOffsetInRadii) +
                                    " R, beyond which a double's round-off is no longer well below the 1e-9 R a "
                                    "plan is exact to");
        }

        /** checkNearOrigin() for the corners of the port rectangle. */
        void checkPortOffsets(const Problem &p)
        {
            const PortGrid &g = p.ports;
            for (double x : {g.xMin, g.xMax})
                for (double y : {g.yMin, g.yMax})
                    checkNearOrigin("ports", p.portFrame * Eigen::Vector3d(x, y, g.z), p.radius);
        }

        /** What the errors call obstacle \e i of a kind: the reader's name, or "<kind>[i]". */
        std::string obstacleField(const std::vector<std::string> &names, const char *kind, std::size_t i)
        {
            return i < names.size() ? names[i] : indexed(kind, i);
        }

        /** The obstacle as messages name it: its field, then its name if it has one. */
        std::string obstacleLabel(const std::string &field, const ObstacleTraits &traits)
        {
            return traits.name.empty() ? field : field + " " + detail::quoted(traits.name);
        }

        /** A target inside a solid obstacle, or within the obstacle's clearance of it, can never
            be reached: name both. \e distance is asked only when the clearance or a shell needs
            it (a mesh's costs a pass over its triangles). */
        template <typename Inside, typename Distance>
        void checkTargetsClear(const Problem &p, const std::string &obstacle, const ObstacleTraits &traits,
                               bool solid, Inside inside, Distance distance)
        {
            const double clearance = traits.clearance;
            // A target on a shell's triangle is computed there to round-off: it counts as on it.
            const double onIt = clearance > 0.0 ? 0.0 : limit::kBoundaryTolerance * p.radius;
            for (std::size_t i = 0; i < p.targets.size(); ++i)
            {
                if (solid && inside(p.targets[i]))
                    failField(targetField(p, i), "lies inside " + obstacle);
                if ((clearance > 0.0 || !solid) && distance(p.targets[i]) <= clearance + onIt)
                    failField(targetField(p, i), clearance > 0.0 ? "lies within " + formatNumber(clearance) + " of " +
                                                                       obstacle + " (its clearance)"
                                                                 : "lies on " + obstacle);
            }
        }

        void checkTraits(const std::string &path, const ObstacleTraits &traits)
        {
            checkNonNegative(path + ".clearance", traits.clearance);
        }

        void checkMesh(const std::string &path, const MeshObstacle &obstacle)
        {
            const TriangleMesh &mesh = obstacle.mesh;
            checkPositive(path + ".scale", obstacle.scale);
            detail::checkTransform(path + ".transform", obstacle.transform);
            if (mesh.triangles.empty())
                failField(path, "has no triangles");
            for (const Eigen::Vector3d &v : mesh.vertices)
                if (!v.allFinite() || v.cwiseAbs().maxCoeff() > limit::kMaxMagnitude)
                    failField(path, "has a vertex that is not a finite number within +-" +
                                        formatNumber(limit::kMaxMagnitude));
            for (const Eigen::Vector3i &t : mesh.triangles)
                if (t.minCoeff() < 0 || std::size_t(t.maxCoeff()) >= mesh.vertices.size())
                    failField(path, "has a triangle whose vertex index is out of range");
            if (obstacle.surface == MeshSurface::Solid)
                if (const std::size_t open = mesh.openEdges())
                    failField(path, "is not a closed surface (" + std::to_string(open) +
                                        " edges not shared by exactly two triangles); use \"surface\": \"shell\"");
        }

        /** Euclidean distance from \e p to \e box (0 inside). */
        double distanceToBox(const AlignedBox &box, const Eigen::Vector3d &p)
        {
            return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
        }

        void checkObstacles(const Problem &p, const ObstacleFields &names)
        {
            checkEntries("obstacles", p.spheres.size() + p.boxes.size() + p.meshes.size(), 0, limit::kMaxObstacles);
            for (std::size_t i = 0; i < p.spheres.size(); ++i)
            {
                const Sphere &sphere = p.spheres[i];
                const ObstacleTraits &traits = traitsAt(p.sphereTraits, i);
                const std::string name = obstacleField(names.spheres, "spheres", i);
                checkPoint(name + ".center", sphere.center);
                checkPositive(name + ".radius", sphere.radius);
                checkTraits(name, traits);
                checkTargetsClear(
                    p, obstacleLabel(name, traits), traits, true,
                    [&](const Eigen::Vector3d &t) { return (t - sphere.center).norm() <= sphere.radius; },
                    [&](const Eigen::Vector3d &t) {
                        return std::max(0.0, (t - sphere.center).norm() - sphere.radius);
                    });
            }
            for (std::size_t i = 0; i < p.boxes.size(); ++i)
            {
                const AlignedBox &box = p.boxes[i];
                const ObstacleTraits &traits = traitsAt(p.boxTraits, i);
                const std::string name = obstacleField(names.boxes, "boxes", i);
                checkBox(name, box);
                checkTraits(name, traits);
                checkTargetsClear(
                    p, obstacleLabel(name, traits), traits, true,
                    [&](const Eigen::Vector3d &t) { return box.contains(t); },
                    [&](const Eigen::Vector3d &t) { return distanceToBox(box, t); });
            }
            for (std::size_t i = 0; i < p.meshes.size(); ++i)
            {
                const MeshObstacle &obstacle = p.meshes[i];
                const std::string name = obstacleField(names.meshes, "meshes", i);
                checkMesh(name, obstacle);
                checkTraits(name, obstacle.traits);
                checkTargetsClear(
                    p, obstacleLabel(name, obstacle.traits), obstacle.traits,
                    obstacle.surface == MeshSurface::Solid,
                    [&](const Eigen::Vector3d &t) { return obstacle.mesh.contains(t); },
                    [&](const Eigen::Vector3d &t) { return obstacle.mesh.distanceTo(t); });
            }
        }

        /** A template's frame (problems built in code may set any): finite and rigid. */
        void checkPortFrame(const Eigen::Isometry3d &frame)
        {
            checkPoint("ports.origin", frame.translation());
            const Eigen::Matrix3d r = frame.linear();
            const double drift = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
            if (!r.allFinite() || !(drift <= limit::kOrthogonalityTolerance) || !(r.determinant() > 0.0))
                failField("ports.u", "the port frame's axes (u, v, u x v) must be orthonormal and finite");
        }

        /** What a template can and cannot be combined with: its first heading is fixed, so a
            constant-curvature needle and refinement have nothing to work with, and an
            axis-aligned box stays one only under a frame that permutes the axes. */
        void checkTemplateUse(const Problem &p, const ObstacleFields &names)
        {
            if (p.entryDirection == EntryDirection::Normal && p.steering == Steering::ConstantCurvature)
                failField("ports.direction",
                          "\"normal\" needs needle.steering \"bounded_curvature\": a constant-curvature needle held "
                          "along the normal reaches only the points of one torus per port");
            if (p.entryDirection == EntryDirection::Normal && p.refine)
                failField("search.refine", "a template's ports and headings are fixed (ports.direction \"normal\"), "
                                           "so there is nothing to refine");
            if (permutesAxes(p.portFrame.linear()))
                return;
            const std::string why = "needs ports.u and ports.v along the coordinate axes (the template turns an "
                                    "axis-aligned box); use a mesh";
            if (p.tissue)
                failField("tissue", why);
            if (!p.boxes.empty())
                failField(obstacleField(names.boxes, "boxes", 0), why);
        }

        /** Labels (from a markups file) name targets in plans: one each, non-empty, distinct. */
        void checkTargetLabels(const std::vector<std::string> &labels, std::size_t targets)
        {
            if (labels.empty())
                return;
            if (labels.size() != targets)
                failField("targets", "has " + std::to_string(targets) + " targets but " +
                                         std::to_string(labels.size()) + " labels");
            for (std::size_t i = 0; i < labels.size(); ++i)
            {
                if (labels[i].empty())
                    failField(indexed("targets", i), "has an empty label");
                for (std::size_t j = 0; j < i; ++j)
                    if (labels[i] == labels[j])
                        failField(indexed("targets", i), "has the label of " + indexed("targets", j));
            }
        }

        void checkLimits(const ClinicalLimits &clinical)
        {
            auto angle = [](const char *key, const std::optional<double> &degrees) {
                if (!degrees)
                    return;
                const std::string path = std::string("limits.") + key;
                checkPositive(path, *degrees);
                if (*degrees > limit::kMaxLimitAngleDeg)
                    failField(path, "must be at most " + formatNumber(limit::kMaxLimitAngleDeg) + " degrees, not " +
                                        detail::formatBeyondLimit(*degrees));
            };
            auto length = [](const char *key, const std::optional<double> &value) {
                if (value)
                    checkPositive(std::string("limits.") + key, *value);
            };
            angle("max_arc_angle_deg", clinical.maxArcAngleDeg);
            angle("max_entry_angle_deg", clinical.maxEntryAngleDeg);
            length("max_depth", clinical.maxDepth);
            length("max_insertion_length", clinical.maxInsertionLength);
            if (clinical.maxSpins)
                checkInteger("limits.max_spins", (unsigned long long)*clinical.maxSpins, 0, limit::kMaxSpinsLimit);
            length("min_clearance", clinical.minClearance);
        }

        void checkReference(const PublishedReference &ref)
        {
            // Display only, but printed: every number must print as one.
            const long long maxTargets = (long long)limit::kMaxTargets;
            if (!ref.order.empty())
            {
                checkEntries("reference.order", ref.order.size(), 1, limit::kMaxTargets);
                for (std::size_t i = 0; i < ref.order.size(); ++i)
                    checkInteger(indexed("reference.order", i), (long long)ref.order[i], 1, maxTargets);
            }
            if (!ref.port.empty())
                checkEntries("reference.port", ref.port.size(), 2, 3);
            checkNumbers("reference.port", ref.port);
            if (!ref.insertionDirection.empty())
                checkEntries("reference.insertion_direction", ref.insertionDirection.size(), 3, 3);
            checkNumbers("reference.insertion_direction", ref.insertionDirection);
            checkEntries("reference.insertions", ref.insertions.size(), 0, limit::kMaxTargets);
            checkNumbers("reference.insertions", ref.insertions);
            checkEntries("reference.retractions", ref.retractions.size(), 0, limit::kMaxTargets);
            checkNumbers("reference.retractions", ref.retractions);
            checkEntries("reference.turn_angles_deg", ref.turnAnglesDeg.size(), 0, limit::kMaxTargets);
            checkNumbers("reference.turn_angles_deg", ref.turnAnglesDeg);
            if (ref.tissueDamage)
                checkNumber("reference.tissue_damage", *ref.tissueDamage);
            if (ref.independentFlexible)
                checkNumber("reference.independent_flexible", *ref.independentFlexible);
            if (ref.independentStraight)
                checkNumber("reference.independent_straight", *ref.independentStraight);
        }

        // The work budget: the first arcs the search would try, and the arcs towards waypoints.

        /** The sets of first arcs one search of \e n targets tries: one set per order (n!), or
            per (first, second) pair of targets (n (n - 1)). */
        double firstArcSets(const Problem &p, std::size_t n)
        {
            double orders = n > 1 ? double(n) * double(n - 1) : 1.0;
            if (orderSearchFor(n, p.orderSearch, p.intermediateTurns) == OrderSearch::Exhaustive)
                for (std::size_t i = 2; i + 2 <= n; ++i)  // the (n - 2)! orders of the rest
                    orders *= double(i);
            return orders;
        }

        /** The sets of first arcs the whole solve may try: the one search, or, with several
            punctures, the search of every subset of the targets (at worst; PunctureSplit.h). */
        double solveFirstArcSets(const Problem &p)
        {
            const std::size_t n = p.targets.size();
            if (p.maxPunctures <= 1)
                return firstArcSets(p, n);
            double sets = 0.0, subsets = 1.0;  // subsets: n choose m
            for (std::size_t m = 1; m <= n; ++m)
            {
                subsets = subsets * double(n - m + 1) / double(m);
                sets += subsets * firstArcSets(p, m);
            }
            return sets;
        }

        void checkWork(const Problem &p)
        {
            const double orders = solveFirstArcSets(p);
            const double ports = double(p.ports.size());
            const double work = orders * ports * double(p.rotationSamples);
            if (work > limit::kMaxFirstArcs)
                failField("search.rotation_samples",
                          "the search would try " + formatNumber(work) + " first arcs (target orders, or target pairs "
                          "without the exhaustive search, x ports x rotations), more than the limit of " +
                              formatNumber(limit::kMaxFirstArcs) +
                              (p.maxPunctures > 1 ? " over every target subset's search; reduce it, ports.grid, "
                                                    "targets or search.max_punctures"
                                                  : "; reduce it, ports.grid or targets"));
            if (p.intermediateTurns > 0)
            {
                // Each intermediate turn tries every waypoint of every plane.
                const double planes =
                    p.intermediateDepths.empty()
                        ? double(std::max<std::size_t>(1, p.spheres.size() + p.boxes.size() + p.meshes.size()))
                        : double(p.intermediateDepths.size());
                const double waypoints = planes * double(p.intermediateGrid) * double(p.intermediateGrid);
                const double legs = orders * ports * waypoints * double(p.intermediateRotations) *
                                    std::pow(waypoints, double(p.intermediateTurns - 1));
                if (legs > limit::kMaxFirstArcs)
                    failField("search.intermediate_turns",
                              "the search would try about " + formatNumber(legs) + " arcs towards waypoints, more than "
                              "the limit of " + formatNumber(limit::kMaxFirstArcs) +
                                  "; reduce it, intermediate_grid, intermediate_rotations or ports.grid");
            }
        }
    }  // namespace

    std::size_t maxTargetsFor(OrderSearch search)
    {
        switch (search)
        {
            case OrderSearch::Exhaustive:
                return limit::kMaxExhaustiveTargets;
            case OrderSearch::BranchAndBound:
                return limit::kMaxBranchAndBoundTargets;
            case OrderSearch::Beam:
                break;
        }
        return limit::kMaxTargets;
    }

    void validateTargets(const std::vector<Eigen::Vector3d> &targets, double radius,
                         std::optional<OrderSearch> orderSearch)
    {
        checkEntries("targets", targets.size(), 1, limit::kMaxTargets);
        for (std::size_t i = 0; i < targets.size(); ++i)
            checkPoint(indexed("targets", i), targets[i]);
        if (orderSearch && targets.size() > maxTargetsFor(*orderSearch))
            failField("search.order_search", "'" + std::string(orderSearchName(*orderSearch)) + "' takes at most " +
                                                 std::to_string(maxTargetsFor(*orderSearch)) + " targets, not " +
                                                 std::to_string(targets.size()) + "; use \"beam\" or \"auto\"");
        for (std::size_t i = 0; i < targets.size(); ++i)
            checkNearOrigin(indexed("targets", i) + " " + formatPoint(targets[i]), targets[i], radius);
        const double coincident = limit::kCoincidenceTolerance * radius;
        for (std::size_t i = 0; i < targets.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if ((targets[i] - targets[j]).norm() <= coincident)
                    failField(indexed("targets", i) + " " + formatPoint(targets[i]),
                              "coincides with " + indexed("targets", j));
    }

    void validatePorts(const PortGrid &ports)
    {
        checkPorts(ports);
    }

    void validateProblem(const Problem &p, const ObstacleFields &names)
    {
        checkPositive("needle.radius", p.radius);
        if (p.radius < limit::kMinRadius)
            failField("needle.radius", "must be at least " + formatNumber(limit::kMinRadius));
        if (p.steering == Steering::BoundedCurvature && p.intermediateTurns > 0)
            failField("needle.steering", "intermediate turns need \"constant_curvature\"");
        checkNumber("needle.diameter", p.needleDiameter);
        if (p.needleDiameter < 0.0 || p.needleDiameter >= p.radius)
            failField("needle.diameter", "must be >= 0 and below the radius, not " + formatNumber(p.needleDiameter));

        validateTargets(p.targets, p.radius, p.orderSearch);
        checkTargetLabels(p.targetLabels, p.targets.size());
        validatePorts(p.ports);
        checkPortFrame(p.portFrame);
        const bool placed = !isIdentityFrame(p.portFrame);
        const Eigen::Isometry3d toSolver = p.portFrame.inverse(Eigen::Isometry);
        checkPortOffsets(p);
        checkSearch(p);
        if (p.tissue)
            checkBox("tissue", *p.tissue);
        for (std::size_t i = 0; i < p.targets.size(); ++i)
        {
            const Eigen::Vector3d &t = p.targets[i];
            if (placed && !((toSolver * t).z() > 0.0))
                failField(targetField(p, i), "lies on the skin side of the template plane (its depth along the "
                                             "normal is " + formatNumber((toSolver * t).z()) + ")");
            if (!placed && !(t.z() > p.ports.z))
                failField(targetField(p, i), "lies on the skin side of the port plane z = " + formatNumber(p.ports.z));
            if (p.tissue && !p.tissue->contains(t))
                failField(targetField(p, i), "lies outside the tissue box");
        }
        checkObstacles(p, names);
        checkTemplateUse(p, names);
        checkLimits(p.limits);
        if (p.reference)
            checkReference(*p.reference);
        checkWork(p);
    }
}  // namespace needleplan
