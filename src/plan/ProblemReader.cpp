#include "needleplan/plan/ProblemReader.h"

#include "FieldChecks.h"
#include "StrictJson.h"
#include "needleplan/Limits.h"
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/SlicerMarkups.h"
#include "needleplan/plan/SolverFrame.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <tuple>

namespace needleplan
{
    namespace
    {
        using nlohmann::json;

        using detail::printable;

        /** A message (of a mesh or markups file's error) on one line: its control characters escaped as
            in JSON, its quotes left as they are. */
        std::string oneLine(const std::string &text)
        {
            std::string out;
            for (const char c : text)
                out += (unsigned char)c < 0x20 ? printable(std::string(1, c)) : std::string(1, c);
            return out;
        }

        /** A JSON value with its path in the document, for errors that name the field. The
            reader checks the document's shape (objects, arrays, types, names, and integers
            against their ranges, before they are stored); validateProblem() checks the values. */
        class Field
        {
        public:
            Field(const json &value, std::string path) : value_(value), path_(std::move(path))
            {
            }

            [[noreturn]] void fail(const std::string &what) const
            {
                detail::failField(path_, what);
            }

            const std::string &path() const
            {
                return path_;
            }

            const json &value() const
            {
                return value_;
            }

            /** An object whose keys are all in \e allowed. */
            const Field &object(std::initializer_list<const char *> allowed) const
            {
                if (!value_.is_object())
                    fail("must be an object");
                for (const auto &item : value_.items())
                {
                    bool known = false;
                    for (const char *key : allowed)
                        known = known || item.key() == key;
                    if (!known)
                        throw ProblemError("unknown field '" + child(printable(item.key())) + "'");
                }
                return *this;
            }

            bool has(const char *key) const
            {
                return value_.contains(key);
            }

            Field at(const char *key) const
            {
                if (!value_.contains(key))
                    throw ProblemError("missing field '" + child(key) + "'");
                return {value_.at(key), child(key)};
            }

            Field at(std::size_t index) const
            {
                return {value_.at(index), path_ + "[" + std::to_string(index) + "]"};
            }

            std::size_t arraySize(std::size_t minSize, std::size_t maxSize) const
            {
                if (!value_.is_array())
                    fail("must be an array");
                detail::checkEntries(path_, value_.size(), minSize, maxSize);
                return value_.size();
            }

            double number() const
            {
                if (!value_.is_number())
                    fail("must be a number");
                return value_.get<double>();  // finite: the parser refuses an overflow
            }

            long long integer(long long lo, long long hi) const
            {
                // An integer beyond 64 bits reaches here as a double: out of range, not "not an integer".
                if (value_.is_number_float() && std::abs(value_.get<double>()) >= 9.2e18)
                    fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                         detail::formatNumber(value_.get<double>()));
                if (!value_.is_number_integer())
                    fail("must be an integer");
                if (value_.is_number_unsigned())
                    detail::checkInteger(path_, value_.get<unsigned long long>(), lo, hi);
                else
                    detail::checkInteger(path_, value_.get<long long>(), lo, hi);
                return value_.get<long long>();
            }

            bool boolean() const
            {
                if (!value_.is_boolean())
                    fail("must be true or false");
                return value_.get<bool>();
            }

            std::string string() const
            {
                if (!value_.is_string())
                    fail("must be a string");
                return value_.get<std::string>();
            }

            Eigen::Vector3d point() const
            {
                arraySize(3, 3);
                return {at(std::size_t(0)).number(), at(std::size_t(1)).number(), at(std::size_t(2)).number()};
            }

            std::vector<double> numbers(std::size_t minSize, std::size_t maxSize) const
            {
                std::vector<double> out(arraySize(minSize, maxSize));
                for (std::size_t i = 0; i < out.size(); ++i)
                    out[i] = at(i).number();
                return out;
            }

        private:
            std::string child(const std::string &key) const
            {
                return path_.empty() ? key : path_ + "." + key;
            }

            const json &value_;
            std::string path_;
        };

        std::pair<double, double> readRange(const Field &f)
        {
            f.arraySize(2, 2);
            return {f.at(std::size_t(0)).number(), f.at(std::size_t(1)).number()};
        }

        /** A string that must be one of \e choices' names, as its value; anything else is
            `must be "a", "b" or "c", not "x"`, the one wording of every such field. */
        template <typename T>
        T readChoice(const Field &f, std::initializer_list<std::pair<const char *, T>> choices)
        {
            const std::string name = f.string();
            std::string names;
            std::size_t k = 0;
            for (const auto &choice : choices)
            {
                if (name == choice.first)
                    return choice.second;
                const char *separator = k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ";
                names += std::string(separator) + "\"" + choice.first + "\"";
                ++k;
            }
            f.fail("must be " + names + ", not \"" + printable(name) + "\"");
        }

        /** frame: the problem's patient coordinate system. */
        CoordinateSystem readCoordinateSystem(const Field &f)
        {
            return readChoice<CoordinateSystem>(f, {{"RAS", CoordinateSystem::RAS}, {"LPS", CoordinateSystem::LPS}});
        }

        /** A file named by the problem, resolved against its directory. */
        std::string resolvedPath(const std::string &name, const std::filesystem::path &baseDirectory)
        {
            const std::filesystem::path path = std::filesystem::path(name);
            return (path.is_absolute() ? path : baseDirectory / path).lexically_normal().string();
        }

        /** targets.points: labels (strings) or point numbers from 1 (integers). */
        std::vector<MarkupsSelector> readSelection(const Field &f)
        {
            std::vector<MarkupsSelector> selection;
            const std::size_t n = f.arraySize(1, limit::kMaxTargets);
            for (std::size_t i = 0; i < n; ++i)
            {
                const Field entry = f.at(i);
                if (entry.value().is_string())
                    selection.emplace_back(entry.string());
                else
                    selection.emplace_back(std::size_t(entry.integer(1, limit::kMaxMarkupsPoint)));
            }
            return selection;
        }

        /** targets from a 3D Slicer markups file: every control point, or those targets.points
            names, converted to the problem's coordinate system, labels kept. */
        void readMarkupsTargets(const Field &f, Problem &p, const std::filesystem::path &baseDirectory)
        {
            f.object({"markups", "points"});
            const Field file = f.at("markups");
            const std::string path = resolvedPath(file.string(), baseDirectory);
            std::vector<MarkupsPoint> points;
            try
            {
                points = readMarkupsPoints(path, p.coordinateSystem);
                if (f.has("points"))
                    points = selectMarkupsPoints(points, readSelection(f.at("points")), "targets.points", path);
            }
            catch (const MarkupsError &e)
            {
                const std::string what = oneLine(e.what());
                // The selection's errors already name their field; the file's name the file.
                if (what.rfind("field '", 0) == 0)
                    throw ProblemError(what);
                file.fail(what);
            }
            if (points.size() > limit::kMaxTargets)
                file.fail("has " + std::to_string(points.size()) + " points, more than " +
                          std::to_string(limit::kMaxTargets) + " targets: pick some with targets.points");
            for (const MarkupsPoint &point : points)
            {
                p.targets.push_back(point.position);
                p.targetLabels.push_back(point.label);
            }
            p.targetsFile = path;
        }

        /** targets: a list of points, or a markups file. */
        void readTargets(const Field &f, Problem &p, const std::filesystem::path &baseDirectory)
        {
            if (f.value().is_object())
                return readMarkupsTargets(f, p, baseDirectory);
            const std::size_t n = f.arraySize(1, limit::kMaxTargets);
            for (std::size_t i = 0; i < n; ++i)
                p.targets.push_back(f.at(i).point());
        }

        /** ports.grid: the counts along the two axes of the port plane. */
        void readPortCounts(const Field &g, PortGrid &grid)
        {
            g.arraySize(2, 2);
            const auto maxPorts = (long long)limit::kMaxPorts;
            grid.nx = std::size_t(g.at(std::size_t(0)).integer(1, maxPorts));
            grid.ny = std::size_t(g.at(std::size_t(1)).integer(1, maxPorts));
        }

        /** ports.direction: "free" or "normal". */
        EntryDirection readEntryDirection(const Field &f)
        {
            return readChoice<EntryDirection>(f, {{"free", EntryDirection::Free}, {"normal", EntryDirection::Normal}});
        }

        /** The x/y/z form: a rectangle of the plane z, in the problem's own coordinates. */
        void readRectanglePorts(const Field &f, Problem &p)
        {
            f.object({"x", "y", "z", "grid", "direction"});
            std::tie(p.ports.xMin, p.ports.xMax) = readRange(f.at("x"));
            std::tie(p.ports.yMin, p.ports.yMax) = readRange(f.at("y"));
            p.ports.z = f.at("z").number();
            readPortCounts(f.at("grid"), p.ports);
        }

        /** ports.u or ports.v: a non-zero direction, each coordinate within the magnitude every
            number of a problem keeps (only its direction is used, so no later check sees it). */
        Eigen::Vector3d readAxis(const Field &f)
        {
            const Eigen::Vector3d axis = f.point();
            for (std::size_t k = 0; k < 3; ++k)
                detail::checkNumber(f.at(k).path(), axis[Eigen::Index(k)]);
            if (!(axis.stableNorm() > 0.0))
                f.fail("must be a non-zero vector");
            return axis;
        }

        /** The template form: holes at origin + i du u + j dv v. In the solver's frame the plane
            is z = 0 and hole (i, j) is at (i du, j dv, 0); portFrame places it. */
        void readTemplatePorts(const Field &f, Problem &p)
        {
            f.object({"origin", "u", "v", "spacing", "grid", "direction"});
            const Eigen::Vector3d origin = f.at("origin").point();
            const Eigen::Vector3d u = readAxis(f.at("u"));
            const Eigen::Vector3d v = readAxis(f.at("v"));
            const double cosine = u.stableNormalized().dot(v.stableNormalized());
            if (std::abs(cosine) > limit::kOrthogonalityTolerance)
                f.at("v").fail("must be orthogonal to ports.u (the cosine of their angle is " +
                               detail::formatNumber(cosine) + ")");
            const Field spacing = f.at("spacing");
            spacing.arraySize(2, 2);
            double step[2];
            for (std::size_t k = 0; k < 2; ++k)
            {
                step[k] = spacing.at(k).number();
                detail::checkPositive(spacing.at(k).path(), step[k]);
            }
            readPortCounts(f.at("grid"), p.ports);
            p.ports.xMin = p.ports.yMin = p.ports.z = 0.0;
            p.ports.xMax = double(p.ports.nx - 1) * step[0];
            p.ports.yMax = double(p.ports.ny - 1) * step[1];
            // The validation checks the span as ports.x and ports.y, which a template has not.
            for (std::size_t k = 0; k < 2; ++k)
                if (const double span = k == 0 ? p.ports.xMax : p.ports.yMax; span > limit::kMaxMagnitude)
                    spacing.at(k).fail("spans " + detail::formatNumber(span) +
                                       " over ports.grid, more than the limit of " +
                                       detail::formatNumber(limit::kMaxMagnitude));
            p.portFrame = templateFrame(origin, u, v);
        }

        /** ports, in either form; "origin" says which. */
        void readPorts(const Field &f, Problem &p)
        {
            if (!f.value().is_object())
                f.fail("must be an object");
            if (f.has("origin"))
                readTemplatePorts(f, p);
            else
                readRectanglePorts(f, p);
            if (f.has("direction"))
                p.entryDirection = readEntryDirection(f.at("direction"));
        }

        AlignedBox readBox(const Field &f)
        {
            return {f.at("min").point(), f.at("max").point()};
        }

        /** A mesh obstacle's "transform": 4 rows of 4 numbers, affine and invertible (checked
            here, before the mesh is mapped by it). */
        Eigen::Matrix4d readTransform(const Field &f)
        {
            Eigen::Matrix4d transform;
            f.arraySize(4, 4);
            for (std::size_t r = 0; r < 4; ++r)
            {
                const std::vector<double> row = f.at(r).numbers(4, 4);
                for (std::size_t c = 0; c < 4; ++c)
                    transform(Eigen::Index(r), Eigen::Index(c)) = row[c];
            }
            detail::checkTransform(f.path(), transform);
            return transform;
        }

        MeshSurface readSurface(const Field &f)
        {
            return readChoice<MeshSurface>(f, {{"solid", MeshSurface::Solid}, {"shell", MeshSurface::Shell}});
        }

        /** The members every obstacle type may have: "name" and "clearance". */
        ObstacleTraits readTraits(const Field &o)
        {
            ObstacleTraits traits;
            if (o.has("name"))
            {
                const Field name = o.at("name");
                traits.name = name.string();
                if (traits.name.empty())
                    name.fail("must not be empty");
            }
            if (o.has("clearance"))
            {
                const Field clearance = o.at("clearance");
                traits.clearance = clearance.number();
                detail::checkNonNegative(clearance.path(), traits.clearance);
            }
            return traits;
        }

        /** Empties a list of traits that are all defaults, so that a problem without names or
            clearances has none (as one built in code), whatever code later does to its spheres. */
        void dropDefaultTraits(std::vector<ObstacleTraits> &traits)
        {
            if (std::all_of(traits.begin(), traits.end(),
                            [](const ObstacleTraits &t) { return t.name.empty() && t.clearance == 0.0; }))
                traits.clear();
        }

        /** The mesh's placement and selection, checked before the file is read. */
        MeshObstacle readMeshOptions(const Field &o)
        {
            MeshObstacle mesh;
            if (o.has("meshes"))
            {
                const Field names = o.at("meshes");
                for (std::size_t i = 0; i < names.arraySize(1, limit::kMaxObstacles); ++i)
                    mesh.meshes.push_back(names.at(i).string());
            }
            if (o.has("scale"))
            {
                const Field scale = o.at("scale");
                mesh.scale = scale.number();
                detail::checkPositive(scale.path(), mesh.scale);
            }
            if (o.has("transform"))
                mesh.transform = readTransform(o.at("transform"));
            if (o.has("surface"))
                mesh.surface = readSurface(o.at("surface"));
            mesh.traits = readTraits(o);
            return mesh;
        }

        MeshObstacle readMesh(const Field &o, const std::filesystem::path &baseDirectory, CoordinateSystem frame)
        {
            const Field file = o.at("file");
            const std::string name = file.string();
            if (name.empty())
                file.fail("must name a mesh file (STL, OBJ, PLY or glTF)");
            MeshObstacle mesh = readMeshOptions(o);
            const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                                         : baseDirectory / name;
            mesh.file = path.lexically_normal().string();
            try
            {
                mesh.mesh = readMeshFile(mesh.file, {mesh.meshes, mesh.scale, mesh.transform, mesh.surface, frame});
            }
            catch (const UnknownMeshName &e)
            {
                o.at("meshes").at(e.index()).fail(oneLine(e.what()));
            }
            catch (const MeshError &e)
            {
                file.fail(oneLine(e.what()));
            }
            return mesh;
        }

        /** The obstacles, each kind in its list, and their fields in the file. */
        void readObstacles(const Field &f, Problem &problem, ObstacleFields &names,
                           const std::filesystem::path &baseDirectory)
        {
            const std::size_t n = f.arraySize(0, limit::kMaxObstacles);
            for (std::size_t i = 0; i < n; ++i)
            {
                const Field o = f.at(i);
                if (!o.value().is_object())
                    o.fail("must be an object");
                const std::string type = o.at("type").string();
                if (type == "sphere")
                {
                    o.object({"type", "center", "radius", "name", "clearance"});
                    problem.spheres.push_back({o.at("center").point(), o.at("radius").number()});
                    problem.sphereTraits.push_back(readTraits(o));
                    names.spheres.push_back(o.path());
                }
                else if (type == "box")
                {
                    o.object({"type", "min", "max", "name", "clearance"});
                    problem.boxes.push_back(readBox(o));
                    problem.boxTraits.push_back(readTraits(o));
                    names.boxes.push_back(o.path());
                }
                else if (type == "mesh")
                {
                    o.object({"type", "file", "meshes", "scale", "transform", "surface", "name", "clearance"});
                    problem.meshes.push_back(readMesh(o, baseDirectory, problem.coordinateSystem));
                    names.meshes.push_back(o.path());
                }
                else
                    o.at("type").fail("unknown obstacle type '" + printable(type) + "' (expected sphere, box or mesh)");
            }
            dropDefaultTraits(problem.sphereTraits);
            dropDefaultTraits(problem.boxTraits);
        }

        /** needle.steering: a Steering's name. */
        Steering readSteering(const Field &f)
        {
            return readChoice<Steering>(f, {{steeringName(Steering::ConstantCurvature), Steering::ConstantCurvature},
                                            {steeringName(Steering::BoundedCurvature), Steering::BoundedCurvature}});
        }

        /** search.order_search: "auto" (unset) or a search's name. */
        std::optional<OrderSearch> readOrderSearch(const Field &f)
        {
            auto named = [](OrderSearch search) {
                return std::pair<const char *, std::optional<OrderSearch>>{orderSearchName(search), search};
            };
            return readChoice<std::optional<OrderSearch>>(
                f, {{"auto", std::nullopt}, named(OrderSearch::Exhaustive), named(OrderSearch::BranchAndBound),
                    named(OrderSearch::Beam)});
        }

        ClinicalLimits readLimits(const Field &f)
        {
            f.object({"max_arc_angle_deg", "max_entry_angle_deg", "max_depth", "max_insertion_length", "max_spins",
                      "min_clearance"});
            ClinicalLimits clinical;
            auto number = [&f](const char *key) -> std::optional<double> {
                return f.has(key) ? std::optional<double>(f.at(key).number()) : std::nullopt;
            };
            clinical.maxArcAngleDeg = number("max_arc_angle_deg");
            clinical.maxEntryAngleDeg = number("max_entry_angle_deg");
            clinical.maxDepth = number("max_depth");
            clinical.maxInsertionLength = number("max_insertion_length");
            if (f.has("max_spins"))
                clinical.maxSpins = unsigned(f.at("max_spins").integer(0, limit::kMaxSpinsLimit));
            clinical.minClearance = number("min_clearance");
            return clinical;
        }

        PublishedReference readReference(const Field &f)
        {
            f.object({"source", "order", "port", "insertion_direction", "insertions", "retractions",
                      "turn_angles_deg", "tissue_damage", "independent_flexible", "independent_straight"});
            constexpr std::size_t kMaxTargets = limit::kMaxTargets;
            PublishedReference ref;
            if (f.has("source"))
                ref.source = f.at("source").string();
            if (f.has("order"))
            {
                const Field order = f.at("order");
                for (std::size_t i = 0; i < order.arraySize(1, kMaxTargets); ++i)
                    ref.order.push_back(int(order.at(i).integer(1, (long long)kMaxTargets)));
            }
            if (f.has("port"))
                ref.port = f.at("port").numbers(2, 3);
            if (f.has("insertion_direction"))
                ref.insertionDirection = f.at("insertion_direction").numbers(3, 3);
            if (f.has("insertions"))
                ref.insertions = f.at("insertions").numbers(0, kMaxTargets);
            if (f.has("retractions"))
                ref.retractions = f.at("retractions").numbers(0, kMaxTargets);
            if (f.has("turn_angles_deg"))
                ref.turnAnglesDeg = f.at("turn_angles_deg").numbers(0, kMaxTargets);
            if (f.has("tissue_damage"))
                ref.tissueDamage = f.at("tissue_damage").number();
            if (f.has("independent_flexible"))
                ref.independentFlexible = f.at("independent_flexible").number();
            if (f.has("independent_straight"))
                ref.independentStraight = f.at("independent_straight").number();
            return ref;
        }

        void readSearch(const Field &search, Problem &p)
        {
            search.object({"rotation_samples", "reachability_filter", "collision_tolerance", "tree_of_arcs", "refine",
                           "order_search", "beam_width", "intermediate_turns", "intermediate_grid",
                           "intermediate_rotations", "intermediate_depths", "max_punctures"});
            p.rotationSamples = unsigned(search.at("rotation_samples").integer(1, limit::kMaxRotationSamples));
            if (search.has("reachability_filter"))
                p.reachabilityFilter = search.at("reachability_filter").boolean();
            if (search.has("refine"))
                p.refine = search.at("refine").boolean();
            if (search.has("tree_of_arcs"))
                p.treeOfArcs = search.at("tree_of_arcs").boolean();
            if (search.has("order_search"))
                p.orderSearch = readOrderSearch(search.at("order_search"));
            if (search.has("intermediate_turns"))
                p.intermediateTurns =
                    unsigned(search.at("intermediate_turns").integer(0, limit::kMaxIntermediateTurns));
            if (search.has("intermediate_grid"))
                p.intermediateGrid = unsigned(search.at("intermediate_grid").integer(1, limit::kMaxIntermediateGrid));
            if (search.has("intermediate_rotations"))
                p.intermediateRotations =
                    unsigned(search.at("intermediate_rotations").integer(1, limit::kMaxIntermediateRotations));
            if (search.has("intermediate_depths"))  // in a Problem, no depths means automatic ones
                p.intermediateDepths = search.at("intermediate_depths").numbers(1, limit::kMaxIntermediateDepths);
            if (search.has("max_punctures"))
                p.maxPunctures = unsigned(search.at("max_punctures").integer(1, limit::kMaxPunctures));
            if (search.has("beam_width"))
                p.beamWidth = unsigned(search.at("beam_width").integer(1, limit::kMaxBeamWidth));
            if (search.has("collision_tolerance"))
            {
                const Field tolerance = search.at("collision_tolerance");
                p.collisionTolerance = tolerance.number();
                detail::checkPositive(tolerance.path(), p.collisionTolerance);  // 0 in a Problem means the default
            }
        }

        Problem readDocument(const json &doc, const std::filesystem::path &baseDirectory)
        {
            if (!doc.is_object())
                throw ProblemError("malformed JSON for a problem: the document must be an object, not " +
                                   std::string(doc.type_name()));
            const Field root(doc, "");
            root.object(
                {"needle", "frame", "targets", "ports", "search", "tissue", "obstacles", "limits", "reference"});
            Problem p;
            const Field needle = root.at("needle");
            needle.object({"radius", "diameter", "steering"});
            p.radius = needle.at("radius").number();
            if (needle.has("diameter"))
                p.needleDiameter = needle.at("diameter").number();
            if (needle.has("steering"))
                p.steering = readSteering(needle.at("steering"));

            if (root.has("frame"))
                p.coordinateSystem = readCoordinateSystem(root.at("frame"));
            readTargets(root.at("targets"), p, baseDirectory);

            readPorts(root.at("ports"), p);
            readSearch(root.at("search"), p);
            if (root.has("tissue"))
            {
                const Field tissue = root.at("tissue");
                tissue.object({"min", "max"});
                p.tissue = readBox(tissue);
            }
            ObstacleFields names;
            if (root.has("obstacles"))
                readObstacles(root.at("obstacles"), p, names, baseDirectory);
            if (root.has("limits"))
                p.limits = readLimits(root.at("limits"));
            if (root.has("reference"))
                p.reference = readReference(root.at("reference"));
            validateProblem(p, names);
            return p;
        }
    }  // namespace

    Problem parseProblem(const std::string &text, const std::string &origin, const std::string &baseDirectory)
    {
        try
        {
            const json doc = detail::parseStrictJson(text);
            return readDocument(doc, baseDirectory.empty() ? std::filesystem::current_path()
                                                           : std::filesystem::path(baseDirectory));
        }
        catch (const detail::StrictJsonError &e)
        {
            throw ProblemError(origin + ": " + e.what());
        }
        catch (const ProblemError &e)
        {
            throw ProblemError(origin + ": " + e.what());
        }
    }

    Problem readProblemFile(const std::string &path)
    {
        std::error_code ec;
        std::ifstream in(path);
        if (!std::filesystem::is_regular_file(path, ec) || !in)
            throw ProblemError(path + ": cannot open the problem file");
        std::ostringstream text;
        text << in.rdbuf();
        return parseProblem(text.str(), path, std::filesystem::absolute(path).parent_path().string());
    }
}  // namespace needleplan
