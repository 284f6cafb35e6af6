#include "needleplan/plan/ProblemReader.h"

#include "needleplan/plan/MeshReader.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

namespace needleplan
{
    namespace
    {
        using nlohmann::json;

        /** Most targets a problem may have (the search's limit). */
        constexpr std::size_t kMaxTargets = 16;
        /** Most targets the exhaustive order search takes (8! orders). */
        constexpr std::size_t kMaxExhaustiveTargets = 8;
        /** Most targets branch and bound takes: it is exact, so its time grows exponentially. */
        constexpr std::size_t kMaxExactTargets = 10;
        /** Most intermediate turns per target: each one multiplies the arcs tried by the waypoints. */
        constexpr long long kMaxIntermediateTurns = 3;
        /** Widest beam accepted. */
        constexpr long long kMaxBeamWidth = 1000000;
        /** Most first arcs (orders x ports x rotations) one search may try: about a minute. */
        constexpr double kMaxFirstArcs = 2e9;
        constexpr std::size_t kMaxPorts = 1000000;
        constexpr long long kMaxRotationSamples = 100000;
        /** Largest magnitude of any length or coordinate: keeps R^4 and |T - C|^4 finite. */
        constexpr double kMaxMagnitude = 1e12;
        /** Smallest radius: keeps the 1e-9 R tolerances above the double's resolution. */
        constexpr double kMinRadius = 1e-9;

        /** A key or string from the file, printable on one line. */
        std::string printable(const std::string &text)
        {
            const std::string quoted = json(text).dump();  // escapes newlines and control characters
            return quoted.substr(1, quoted.size() - 2);
        }

        std::string formatNumber(double v)
        {
            std::ostringstream out;
            out.precision(12);
            out << v;
            return out.str();
        }

        std::string formatPoint(const Eigen::Vector3d &p)
        {
            return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
        }

        /** The DOM parser of nlohmann::json, also tracking where in the document it is, so that
            errors the parser itself raises (syntax, a number overflowing to infinity) name the
            field too. */
        class PathTrackingSax : public nlohmann::detail::json_sax_dom_parser<json>
        {
            using Base = nlohmann::detail::json_sax_dom_parser<json>;

        public:
            explicit PathTrackingSax(json &document) : Base(document, true)
            {
            }

            bool null()
            {
                return element() && Base::null();
            }
            bool boolean(bool v)
            {
                return element() && Base::boolean(v);
            }
            bool number_integer(json::number_integer_t v)
            {
                return element() && Base::number_integer(v);
            }
            bool number_unsigned(json::number_unsigned_t v)
            {
                return element() && Base::number_unsigned(v);
            }
            bool number_float(json::number_float_t v, const json::string_t &text)
            {
                return element() && Base::number_float(v, text);
            }
            bool string(json::string_t &v)
            {
                return element() && Base::string(v);
            }
            bool start_object(std::size_t n)
            {
                element();
                frames_.push_back({false, "", 0, {}});
                return Base::start_object(n);
            }
            bool key(json::string_t &k)
            {
                frames_.back().key = k;
                // A repeated key would silently replace the first value: a typo must not pass.
                if (!frames_.back().keys.insert(k).second)
                    throw ProblemError("field '" + printable(pendingPath()) + "': appears twice in the same object");
                return Base::key(k);
            }
            bool end_object()
            {
                frames_.pop_back();
                return Base::end_object();
            }
            bool start_array(std::size_t n)
            {
                element();
                frames_.push_back({true, "", 0, {}});
                return Base::start_array(n);
            }
            bool end_array()
            {
                frames_.pop_back();
                return Base::end_array();
            }
            template <class Exception>
            bool parse_error(std::size_t, const std::string &, const Exception &ex)
            {
                std::string what = ex.what();
                const auto bracket = what.find("] ");
                if (bracket != std::string::npos)
                    what = what.substr(bracket + 2);  // drop "[json.exception.parse_error.101] "
                const std::string where = printable(pendingPath());  // a key may hold a newline
                if (ex.id == 406)  // out_of_range.406: a number beyond the double range
                    throw ProblemError("field '" + where + "': must be a finite number (" + what + ")");
                throw ProblemError("malformed JSON" + (where.empty() ? std::string() : " at '" + where + "'") +
                                   ": " + what);
            }

        private:
            struct Frame
            {
                bool array;
                std::string key;
                std::size_t count;
                std::set<std::string> keys;  // of an object, seen so far
            };

            /** Counts a value as the next element of the array it is in. */
            bool element()
            {
                if (!frames_.empty() && frames_.back().array)
                    ++frames_.back().count;
                return true;
            }

            /** Path of the value being read when the error struck. */
            std::string pendingPath() const
            {
                // An enclosing array's open element is its last counted one; the innermost
                // array's pending element has not been counted yet.
                std::string path;
                for (std::size_t i = 0; i < frames_.size(); ++i)
                {
                    const Frame &f = frames_[i];
                    if (f.array)
                        path += "[" + std::to_string(i + 1 == frames_.size() ? f.count : f.count - 1) + "]";
                    else if (!f.key.empty())
                        path += (path.empty() ? "" : ".") + f.key;
                }
                return path;
            }

            std::vector<Frame> frames_;
        };

        /** A JSON value with its path in the document, for errors that name the field. */
        class Field
        {
        public:
            Field(const json &value, std::string path) : value_(value), path_(std::move(path))
            {
            }

            [[noreturn]] void fail(const std::string &what) const
            {
                throw ProblemError("field '" + path_ + "': " + what);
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
                const std::size_t n = value_.size();
                if (n < minSize || n > maxSize)
                {
                    if (minSize == maxSize)
                        fail("must have " + std::to_string(minSize) + " entries, not " + std::to_string(n));
                    fail("must have " + std::to_string(minSize) + " to " + std::to_string(maxSize) + " entries, not " +
                         std::to_string(n));
                }
                return n;
            }

            double number() const
            {
                if (!value_.is_number())
                    fail("must be a number");
                const double v = value_.get<double>();
                if (!std::isfinite(v))
                    fail("must be a finite number");
                if (std::abs(v) > kMaxMagnitude)
                    fail("must be within +-" + formatNumber(kMaxMagnitude) + ", not " + formatNumber(v));
                return v;
            }

            double positive() const
            {
                const double v = number();
                if (!(v > 0.0))
                    fail("must be > 0, not " + formatNumber(v));
                return v;
            }

            long long integer(long long lo, long long hi) const
            {
                if (!value_.is_number_integer())
                    fail("must be an integer");
                if (value_.is_number_unsigned() && value_.get<unsigned long long>() > (unsigned long long)hi)
                    fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                         value_.dump());
                const long long v = value_.get<long long>();
                if (v < lo || v > hi)
                    fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                         std::to_string(v));
                return v;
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
            const double lo = f.at(std::size_t(0)).number();
            const double hi = f.at(std::size_t(1)).number();
            if (lo > hi)
                f.fail("inverted range [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
            return {lo, hi};
        }

        std::size_t readCount(const Field &grid, std::size_t axis, std::pair<double, double> range, const char *name)
        {
            const Field f = grid.at(axis);
            const auto n = std::size_t(f.integer(1, kMaxPorts));
            const bool point = range.first == range.second;
            if (n == 1 && !point)
                f.fail(std::string("a count of 1 needs ports.") + name + " to have equal ends");
            if (n > 1 && point)
                f.fail(std::string("ports.") + name + " is an empty range, so its count must be 1");
            return n;
        }

        PortGrid readPorts(const Field &f)
        {
            f.object({"x", "y", "z", "grid"});
            PortGrid grid;
            const auto x = readRange(f.at("x"));
            const auto y = readRange(f.at("y"));
            grid.xMin = x.first;
            grid.xMax = x.second;
            grid.yMin = y.first;
            grid.yMax = y.second;
            grid.z = f.at("z").number();
            const Field g = f.at("grid");
            g.arraySize(2, 2);
            grid.nx = readCount(g, 0, x, "x");
            grid.ny = readCount(g, 1, y, "y");
            if (grid.size() > kMaxPorts)
                g.fail("at most " + std::to_string(kMaxPorts) + " ports, not " + std::to_string(grid.size()));
            return grid;
        }

        AlignedBox readBox(const Field &f, const char *minKey, const char *maxKey)
        {
            AlignedBox box{f.at(minKey).point(), f.at(maxKey).point()};
            for (int i = 0; i < 3; ++i)
                if (!(box.min[i] < box.max[i]))
                    f.fail(std::string("'") + minKey + "' must be below '" + maxKey + "' in every coordinate");
            return box;
        }

        /** A target inside an obstacle can never be reached: name both. */
        template <typename Inside>
        void checkTargetsOutside(const Field &targets, const Problem &p, const Field &obstacle, Inside inside)
        {
            for (std::size_t i = 0; i < p.targets.size(); ++i)
                if (inside(p.targets[i]))
                    throw ProblemError("field '" + targets.at(i).path() + " " + formatPoint(p.targets[i]) +
                                       "': lies inside " + obstacle.path());
        }

        MeshObstacle readMesh(const Field &o, const std::filesystem::path &baseDirectory)
        {
            const Field file = o.at("file");
            const std::string name = file.string();
            if (name.empty())
                file.fail("must name a mesh file (STL or OBJ)");
            const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                                         : baseDirectory / name;
            MeshObstacle mesh;
            mesh.file = path.lexically_normal().string();
            try
            {
                mesh.mesh = readMeshFile(mesh.file);
            }
            catch (const MeshError &e)
            {
                file.fail(printable(e.what()));
            }
            return mesh;
        }

        void readObstacles(const Field &f, const Field &targets, Problem &problem,
                           const std::filesystem::path &baseDirectory)
        {
            const std::size_t n = f.arraySize(0, 100000);
            for (std::size_t i = 0; i < n; ++i)
            {
                const Field o = f.at(i);
                if (!o.value().is_object())
                    o.fail("must be an object");
                const std::string type = o.at("type").string();
                if (type == "sphere")
                {
                    o.object({"type", "center", "radius"});
                    const Sphere sphere{o.at("center").point(), o.at("radius").positive()};
                    checkTargetsOutside(targets, problem, o,
                                        [&](const Eigen::Vector3d &t) { return (t - sphere.center).norm() <= sphere.radius; });
                    problem.spheres.push_back(sphere);
                }
                else if (type == "box")
                {
                    o.object({"type", "min", "max"});
                    const AlignedBox box = readBox(o, "min", "max");
                    checkTargetsOutside(targets, problem, o, [&](const Eigen::Vector3d &t) { return box.contains(t); });
                    problem.boxes.push_back(box);
                }
                else if (type == "mesh")
                {
                    o.object({"type", "file"});
                    MeshObstacle mesh = readMesh(o, baseDirectory);
                    checkTargetsOutside(targets, problem, o, [&](const Eigen::Vector3d &t) { return mesh.mesh.contains(t); });
                    problem.meshes.push_back(std::move(mesh));
                }
                else
                    o.at("type").fail("unknown obstacle type '" + printable(type) + "' (expected sphere, box or mesh)");
            }
        }

        /** search.order_search: "auto" (unset) or a search that can take \e targets targets. */
        std::optional<OrderSearch> readOrderSearch(const Field &f, std::size_t targets)
        {
            const std::string name = f.string();
            if (name == "auto")
                return std::nullopt;
            for (OrderSearch search : {OrderSearch::Exhaustive, OrderSearch::BranchAndBound, OrderSearch::Beam})
                if (name == orderSearchName(search))
                {
                    const std::size_t most = search == OrderSearch::Exhaustive       ? kMaxExhaustiveTargets
                                             : search == OrderSearch::BranchAndBound ? kMaxExactTargets
                                                                                     : kMaxTargets;
                    if (targets > most)
                        f.fail("'" + name + "' takes at most " + std::to_string(most) + " targets, not " +
                               std::to_string(targets) + "; use \"beam\" or \"auto\"");
                    return search;
                }
            f.fail("must be \"auto\", \"exhaustive\", \"branch_and_bound\" or \"beam\", not \"" + printable(name) + "\"");
        }

        ClinicalLimits readLimits(const Field &f)
        {
            f.object({"max_arc_angle_deg", "max_entry_angle_deg", "max_depth", "max_insertion_length", "max_spins",
                      "min_clearance"});
            ClinicalLimits limits;
            auto angle = [&f](const char *key) -> std::optional<double> {
                if (!f.has(key))
                    return std::nullopt;
                const double degrees = f.at(key).positive();
                if (degrees > 180.0)
                    f.at(key).fail("must be at most 180 degrees, not " + formatNumber(degrees));
                return degrees;
            };
            auto length = [&f](const char *key) -> std::optional<double> {
                return f.has(key) ? std::optional<double>(f.at(key).positive()) : std::nullopt;
            };
            limits.maxArcAngleDeg = angle("max_arc_angle_deg");
            limits.maxEntryAngleDeg = angle("max_entry_angle_deg");
            limits.maxDepth = length("max_depth");
            limits.maxInsertionLength = length("max_insertion_length");
            if (f.has("max_spins"))
                limits.maxSpins = unsigned(f.at("max_spins").integer(0, 1000));
            limits.minClearance = length("min_clearance");
            return limits;
        }

        PublishedReference readReference(const Field &f)
        {
            f.object({"source", "order", "port", "insertion_direction", "insertions", "retractions",
                      "turn_angles_deg", "tissue_damage", "independent_flexible", "independent_straight"});
            PublishedReference ref;
            if (f.has("source"))
                ref.source = f.at("source").string();
            if (f.has("order"))
            {
                const Field order = f.at("order");
                for (std::size_t i = 0; i < order.arraySize(1, kMaxTargets); ++i)
                    ref.order.push_back(int(order.at(i).integer(1, kMaxTargets)));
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

        void checkTargets(const Field &f, const Problem &p)
        {
            const double coincident = 1e-9 * p.radius;
            for (std::size_t i = 0; i < p.targets.size(); ++i)
            {
                const Eigen::Vector3d &t = p.targets[i];
                const std::string name = f.at(i).path() + " " + formatPoint(t);
                if (!(t.z() > p.ports.z))
                    throw ProblemError("field '" + name + "': lies on the skin side of the port plane z = " +
                                       formatNumber(p.ports.z));
                if (p.tissue && !p.tissue->contains(t))
                    throw ProblemError("field '" + name + "': lies outside the tissue box");
                for (std::size_t j = 0; j < i; ++j)
                    if ((t - p.targets[j]).norm() <= coincident)
                        throw ProblemError("field '" + name + "': coincides with targets[" + std::to_string(j) + "]");
            }
        }

        Problem readDocument(const json &doc, const std::filesystem::path &baseDirectory)
        {
            if (!doc.is_object())
                throw ProblemError("malformed JSON for a problem: the document must be an object, not " +
                                   std::string(doc.type_name()));
            const Field root(doc, "");
            root.object({"needle", "targets", "ports", "search", "tissue", "obstacles", "limits", "reference"});
            Problem p;
            const Field needle = root.at("needle");
            needle.object({"radius", "diameter"});
            p.radius = needle.at("radius").positive();
            if (p.radius < kMinRadius)
                needle.at("radius").fail("must be at least " + formatNumber(kMinRadius));
            if (needle.has("diameter"))
            {
                p.needleDiameter = needle.at("diameter").number();
                if (p.needleDiameter < 0.0 || p.needleDiameter >= p.radius)
                    needle.at("diameter").fail("must be >= 0 and below the radius, not " + formatNumber(p.needleDiameter));
            }

            const Field targets = root.at("targets");
            const std::size_t n = targets.arraySize(1, kMaxTargets);
            for (std::size_t i = 0; i < n; ++i)
                p.targets.push_back(targets.at(i).point());

            p.ports = readPorts(root.at("ports"));

            const Field search = root.at("search");
            search.object({"rotation_samples", "reachability_filter", "collision_tolerance", "tree_of_arcs", "refine",
                           "order_search", "beam_width", "intermediate_turns", "intermediate_grid",
                           "intermediate_rotations", "intermediate_depths"});
            p.rotationSamples = unsigned(search.at("rotation_samples").integer(1, kMaxRotationSamples));
            if (search.has("reachability_filter"))
                p.reachabilityFilter = search.at("reachability_filter").boolean();
            if (search.has("refine"))
                p.refine = search.at("refine").boolean();
            if (search.has("tree_of_arcs"))
                p.treeOfArcs = search.at("tree_of_arcs").boolean();
            if (search.has("order_search"))
                p.orderSearch = readOrderSearch(search.at("order_search"), n);
            if (search.has("intermediate_turns"))
                p.intermediateTurns = unsigned(search.at("intermediate_turns").integer(0, kMaxIntermediateTurns));
            if (search.has("intermediate_grid"))
                p.intermediateGrid = unsigned(search.at("intermediate_grid").integer(1, 50));
            if (search.has("intermediate_rotations"))
                p.intermediateRotations = unsigned(search.at("intermediate_rotations").integer(1, 3600));
            if (search.has("intermediate_depths"))
            {
                const Field depths = search.at("intermediate_depths");
                p.intermediateDepths = depths.numbers(1, 16);
                for (std::size_t i = 0; i < p.intermediateDepths.size(); ++i)
                    if (!(p.intermediateDepths[i] > p.ports.z))
                        depths.at(i).fail("must lie below the skin (z > ports.z = " + formatNumber(p.ports.z) + ")");
            }
            if (search.has("beam_width"))
                p.beamWidth = unsigned(search.at("beam_width").integer(1, kMaxBeamWidth));
            if (search.has("collision_tolerance"))
            {
                p.collisionTolerance = search.at("collision_tolerance").positive();
                if (p.collisionTolerance > 0.1 * p.radius || p.collisionTolerance < 1e-6 * p.radius)
                    search.at("collision_tolerance")
                        .fail("must be between 1e-6 R and R / 10 (" + formatNumber(1e-6 * p.radius) + " to " +
                              formatNumber(0.1 * p.radius) + ")");
            }

            if (root.has("tissue"))
            {
                const Field tissue = root.at("tissue");
                tissue.object({"min", "max"});
                p.tissue = readBox(tissue, "min", "max");
            }
            checkTargets(targets, p);
            if (root.has("obstacles"))
                readObstacles(root.at("obstacles"), targets, p, baseDirectory);
            if (root.has("limits"))
                p.limits = readLimits(root.at("limits"));
            if (root.has("reference"))
                p.reference = readReference(root.at("reference"));

            // The first arcs tried: one set per order, or per (first, second) pair of targets.
            double orders = n > 1 ? double(n) * double(n - 1) : 1.0;
            if (orderSearchFor(n, p.orderSearch, p.intermediateTurns) == OrderSearch::Exhaustive)
                for (std::size_t i = 3; i <= n; ++i)
                    orders *= double(i);
            const double work = orders * double(p.ports.size()) * double(p.rotationSamples);
            if (work > kMaxFirstArcs)
                search.at("rotation_samples")
                    .fail("the search would try " + formatNumber(work) + " first arcs (target orders, or target pairs "
                          "without the exhaustive search, x ports x rotations), more than the limit of " +
                          formatNumber(kMaxFirstArcs) + "; reduce it, ports.grid or targets");
            if (p.intermediateTurns > 0)
            {
                // Each intermediate turn tries every waypoint of every plane.
                const double planes = p.intermediateDepths.empty()
                                          ? double(std::max<std::size_t>(1, p.spheres.size() + p.boxes.size() + p.meshes.size()))
                                          : double(p.intermediateDepths.size());
                const double waypoints = planes * double(p.intermediateGrid) * double(p.intermediateGrid);
                const double legs = orders * double(p.ports.size()) * waypoints * double(p.intermediateRotations) *
                                    std::pow(waypoints, double(p.intermediateTurns - 1));
                if (legs > kMaxFirstArcs)
                    search.at("intermediate_turns")
                        .fail("the search would try about " + formatNumber(legs) + " arcs towards waypoints, more than "
                              "the limit of " + formatNumber(kMaxFirstArcs) +
                              "; reduce it, intermediate_grid, intermediate_rotations or ports.grid");
            }
            return p;
        }
    }  // namespace

    Problem parseProblem(const std::string &text, const std::string &origin, const std::string &baseDirectory)
    {
        json doc;
        PathTrackingSax sax(doc);
        try
        {
            json::sax_parse(text, &sax);
            return readDocument(doc, baseDirectory.empty() ? std::filesystem::current_path() : std::filesystem::path(baseDirectory));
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
