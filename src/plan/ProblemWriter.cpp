#include "needleplan/plan/ProblemWriter.h"

#include "needleplan/plan/SolverFrame.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        using nlohmann::ordered_json;

        ordered_json point(const Eigen::Vector3d &p)
        {
            return ordered_json::array({p.x(), p.y(), p.z()});
        }

        /** Writes \e value under \e key unless it is the default. */
        template <class T>
        void putUnlessDefault(ordered_json &out, const char *key, const T &value, const T &standard)
        {
            if (value != standard)
                out[key] = value;
        }

        ordered_json searchSection(const Problem &p)
        {
            const Problem d;
            ordered_json search;
            search["rotation_samples"] = p.rotationSamples;
            putUnlessDefault(search, "reachability_filter", p.reachabilityFilter, d.reachabilityFilter);
            putUnlessDefault(search, "tree_of_arcs", p.treeOfArcs, d.treeOfArcs);
            putUnlessDefault(search, "refine", p.refine, d.refine);
            if (p.orderSearch)
                search["order_search"] = orderSearchName(*p.orderSearch);
            putUnlessDefault(search, "beam_width", p.beamWidth, d.beamWidth);
            putUnlessDefault(search, "intermediate_turns", p.intermediateTurns, d.intermediateTurns);
            putUnlessDefault(search, "intermediate_grid", p.intermediateGrid, d.intermediateGrid);
            putUnlessDefault(search, "intermediate_rotations", p.intermediateRotations, d.intermediateRotations);
            putUnlessDefault(search, "intermediate_depths", p.intermediateDepths, d.intermediateDepths);
            putUnlessDefault(search, "collision_tolerance", p.collisionTolerance, d.collisionTolerance);
            putUnlessDefault(search, "max_punctures", p.maxPunctures, d.maxPunctures);
            return search;
        }

        /** Adds an obstacle's name and clearance, if set. */
        ordered_json withTraits(ordered_json obstacle, const ObstacleTraits &traits)
        {
            if (!traits.name.empty())
                obstacle["name"] = traits.name;
            putUnlessDefault(obstacle, "clearance", traits.clearance, 0.0);
            return obstacle;
        }

        /** A mesh obstacle as its file reference, selection and placement (not its triangles). */
        ordered_json meshObstacle(const MeshObstacle &m, const std::string &meshBase)
        {
            const MeshObstacle d;
            const std::string file =
                meshBase.empty() ? m.file : std::filesystem::path(m.file).lexically_relative(meshBase).string();
            ordered_json out = {{"type", "mesh"}, {"file", file}};
            putUnlessDefault(out, "meshes", m.meshes, d.meshes);
            putUnlessDefault(out, "scale", m.scale, d.scale);
            if (m.transform != d.transform)
            {
                out["transform"] = ordered_json::array();
                for (int r = 0; r < 4; ++r)
                    out["transform"].push_back(
                        {m.transform(r, 0), m.transform(r, 1), m.transform(r, 2), m.transform(r, 3)});
            }
            if (m.surface == MeshSurface::Shell)
                out["surface"] = "shell";
            return withTraits(out, m.traits);
        }

        ordered_json obstacles(const Problem &p, const std::string &meshBase)
        {
            ordered_json list = ordered_json::array();
            for (std::size_t i = 0; i < p.spheres.size(); ++i)
            {
                const Sphere &s = p.spheres[i];
                list.push_back(withTraits({{"type", "sphere"}, {"center", point(s.center)}, {"radius", s.radius}},
                                          traitsAt(p.sphereTraits, i)));
            }
            for (std::size_t i = 0; i < p.boxes.size(); ++i)
            {
                const AlignedBox &b = p.boxes[i];
                list.push_back(withTraits({{"type", "box"}, {"min", point(b.min)}, {"max", point(b.max)}},
                                          traitsAt(p.boxTraits, i)));
            }
            for (const MeshObstacle &m : p.meshes)
                list.push_back(meshObstacle(m, meshBase));
            return list;
        }

        /** Writes \e value under \e key if it is set. */
        template <class T>
        void putIfSet(ordered_json &out, const char *key, const std::optional<T> &value)
        {
            if (value)
                out[key] = *value;
        }

        ordered_json limits(const ClinicalLimits &l)
        {
            ordered_json out = ordered_json::object();
            putIfSet(out, "max_arc_angle_deg", l.maxArcAngleDeg);
            putIfSet(out, "max_entry_angle_deg", l.maxEntryAngleDeg);
            putIfSet(out, "max_depth", l.maxDepth);
            putIfSet(out, "max_insertion_length", l.maxInsertionLength);
            putIfSet(out, "max_spins", l.maxSpins);
            putIfSet(out, "min_clearance", l.minClearance);
            return out;
        }

        /** A template's hole spacing along one axis, from its grid (any value > 0 for one hole). */
        double spacing(double extent, std::size_t count)
        {
            return count > 1 ? extent / double(count - 1) : 1.0;
        }

        /** ports in the form it was read in: the x/y/z rectangle, or the template's plane. */
        ordered_json ports(const Problem &p)
        {
            ordered_json section;
            if (isIdentityFrame(p.portFrame))
                section = {{"x", {p.ports.xMin, p.ports.xMax}},
                           {"y", {p.ports.yMin, p.ports.yMax}},
                           {"z", p.ports.z},
                           {"grid", {p.ports.nx, p.ports.ny}}};
            else
                section = {{"origin", point(p.portFrame * Eigen::Vector3d(p.ports.xMin, p.ports.yMin, p.ports.z))},
                           {"u", point(p.portFrame.linear().col(0))},
                           {"v", point(p.portFrame.linear().col(1))},
                           {"spacing", {spacing(p.ports.xMax - p.ports.xMin, p.ports.nx),
                                        spacing(p.ports.yMax - p.ports.yMin, p.ports.ny)}},
                           {"grid", {p.ports.nx, p.ports.ny}}};
            if (p.entryDirection == EntryDirection::Normal)
                section["direction"] = "normal";
            return section;
        }
    }  // namespace

    std::string problemToJson(const Problem &p, const std::string &meshBase)
    {
        ordered_json doc;
        doc["needle"] = {{"radius", p.radius}};
        if (p.needleDiameter > 0.0)
            doc["needle"]["diameter"] = p.needleDiameter;
        if (p.steering != Steering::ConstantCurvature)
            doc["needle"]["steering"] = steeringName(p.steering);
        doc["targets"] = ordered_json::array();
        for (const Eigen::Vector3d &t : p.targets)
            doc["targets"].push_back(point(t));
        doc["ports"] = ports(p);
        doc["search"] = searchSection(p);
        if (p.tissue)
            doc["tissue"] = {{"min", point(p.tissue->min)}, {"max", point(p.tissue->max)}};
        if (!p.spheres.empty() || !p.boxes.empty() || !p.meshes.empty())
            doc["obstacles"] = obstacles(p, meshBase);
        const ordered_json limitSection = limits(p.limits);
        if (!limitSection.empty())
            doc["limits"] = limitSection;
        try
        {
            return doc.dump(2) + "\n";
        }
        catch (const nlohmann::ordered_json::type_error &)
        {
            // A mesh file's path need not be UTF-8 on Linux; rewritten, it would name another file.
            throw std::invalid_argument("the problem cannot be written as JSON: a mesh file's path (or another "
                                        "string) is not UTF-8");
        }
    }
}  // namespace needleplan
