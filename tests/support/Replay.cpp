#include "support/Replay.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>

#include <cmath>
#include <fstream>
#include <iterator>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <sstream>

namespace replay
{
    namespace
    {
        using nlohmann::json;

        Eigen::Vector3d vec(const json &j)
        {
            return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
        }

        json readJson(const std::string &path)
        {
            std::ifstream in(path);
            if (!in)
                throw std::runtime_error("replay: cannot open " + path);
            return json::parse(in);
        }

        /** Distance from p to the triangle abc (Ericson, Real-Time Collision Detection, 5.1.5). */
        double pointTriangleDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                     const Eigen::Vector3d &c)
        {
            const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
            const double d1 = ab.dot(ap), d2 = ac.dot(ap);
            if (d1 <= 0 && d2 <= 0)
                return ap.norm();
            const Eigen::Vector3d bp = p - b;
            const double d3 = ab.dot(bp), d4 = ac.dot(bp);
            if (d3 >= 0 && d4 <= d3)
                return bp.norm();
            const double vc = d1 * d4 - d3 * d2;
            if (vc <= 0 && d1 >= 0 && d3 <= 0)
                return (p - (a + ab * (d1 / (d1 - d3)))).norm();
            const Eigen::Vector3d cp = p - c;
            const double d5 = ab.dot(cp), d6 = ac.dot(cp);
            if (d6 >= 0 && d5 <= d6)
                return cp.norm();
            const double vb = d5 * d2 - d1 * d6;
            if (vb <= 0 && d2 >= 0 && d6 <= 0)
                return (p - (a + ac * (d2 / (d2 - d6)))).norm();
            const double va = d3 * d6 - d5 * d4;
            if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
                return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
            const double denom = 1.0 / (va + vb + vc);
            return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
        }

        /** Inside a closed surface: odd number of crossings of a ray (Moller-Trumbore). */
        bool insideMesh(const Eigen::Vector3d &p, const std::vector<Eigen::Vector3d> &tri, std::size_t from,
                        std::size_t to, const Eigen::Vector3d &dir)
        {
            int crossings = 0;
            for (std::size_t i = from; i + 2 < to; i += 3)
            {
                const Eigen::Vector3d e1 = tri[i + 1] - tri[i], e2 = tri[i + 2] - tri[i];
                const Eigen::Vector3d h = dir.cross(e2);
                const double det = e1.dot(h);
                if (std::abs(det) < 1e-15)
                    continue;
                const Eigen::Vector3d s = p - tri[i];
                const double u = s.dot(h) / det;
                const Eigen::Vector3d q = s.cross(e1);
                const double v = dir.dot(q) / det;
                if (u < 0 || v < 0 || u + v > 1)
                    continue;
                if (e2.dot(q) / det > 0)
                    ++crossings;
            }
            return crossings % 2 == 1;
        }

        /** A mesh's triangles in chunks, each with its bounding box: the replay's distances and
            inside tests skip a chunk whose box cannot matter, so they stay exact on organ meshes
            of a hundred thousand triangles without costing a pass over all of them per point. */
        struct ChunkedMesh
        {
            static constexpr std::size_t kChunk = 64;  // triangles per chunk
            const std::vector<Eigen::Vector3d> *triangles{nullptr};  // three points each
            std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;  // per chunk: min, max

            explicit ChunkedMesh(const std::vector<Eigen::Vector3d> &tri) : triangles(&tri)
            {
                for (std::size_t c = 0; c * 3 * kChunk < tri.size(); ++c)
                {
                    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
                    for (std::size_t i = c * 3 * kChunk; i < end(c); ++i)
                    {
                        lo = lo.cwiseMin(tri[i]);
                        hi = hi.cwiseMax(tri[i]);
                    }
                    boxes.emplace_back(lo, hi);
                }
            }
            std::size_t end(std::size_t c) const
            {
                return std::min(triangles->size(), (c + 1) * 3 * kChunk);
            }
        };

        /** Unsigned distance from p to the mesh (exact: a chunk farther than the best so far is skipped). */
        double meshDistance(const Eigen::Vector3d &p, const ChunkedMesh &mesh)
        {
            const std::vector<Eigen::Vector3d> &tri = *mesh.triangles;
            double d = 1e300;
            for (std::size_t c = 0; c < mesh.boxes.size(); ++c)
            {
                const Eigen::Vector3d outside =
                    (mesh.boxes[c].first - p).cwiseMax(p - mesh.boxes[c].second).cwiseMax(0.0);
                if (outside.norm() >= d)
                    continue;
                for (std::size_t i = c * 3 * ChunkedMesh::kChunk; i + 2 < mesh.end(c); i += 3)
                    d = std::min(d, pointTriangleDistance(p, tri[i], tri[i + 1], tri[i + 2]));
            }
            return d;
        }

        /** Whether the ray p + s dir (s >= 0) meets the box lo..hi (slabs; dir has no zero entry). */
        bool rayMeetsBox(const Eigen::Vector3d &p, const Eigen::Vector3d &dir, const Eigen::Vector3d &lo,
                         const Eigen::Vector3d &hi)
        {
            double near = 0.0, far = 1e300;
            for (int k = 0; k < 3; ++k)
            {
                const double a = (lo[k] - p[k]) / dir[k], b = (hi[k] - p[k]) / dir[k];
                near = std::max(near, std::min(a, b));
                far = std::min(far, std::max(a, b));
            }
            return near <= far;
        }

        /** Ray parity from p (a fixed skew direction), over the chunks the ray meets only. */
        bool insideChunkedMesh(const Eigen::Vector3d &p, const ChunkedMesh &mesh)
        {
            const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.3124, 0.7542).normalized();
            int crossings = 0;
            for (std::size_t c = 0; c < mesh.boxes.size(); ++c)
                if (rayMeetsBox(p, dir, mesh.boxes[c].first, mesh.boxes[c].second))
                    crossings += insideMesh(p, *mesh.triangles, c * 3 * ChunkedMesh::kChunk, mesh.end(c), dir) ? 1 : 0;
            return crossings % 2 == 1;
        }

        /** Signed distance from p to a box: negative inside. */
        double boxDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
        {
            const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
            if (outside.norm() > 0)
                return outside.norm();
            return -((p - lo).cwiseMin(hi - p)).minCoeff();
        }

        /** The replay's own reader of ASCII STL ("vertex x y z") and OBJ ("v", "f") files. */
        /** Triangles of the meshes under a node (all, or those named, by node or mesh name),
            with the node transforms: assimp reads the file, the selection is the replay's own. */
        void collectSceneTriangles(const aiScene &scene, const aiNode &node, const aiMatrix4x4 &parent, bool taken,
                                   const std::vector<std::string> &names, std::vector<Eigen::Vector3d> &out)
        {
            const aiMatrix4x4 transform = parent * node.mTransformation;
            auto named = [&names](const aiString &name) {
                return std::find(names.begin(), names.end(), std::string(name.C_Str())) != names.end();
            };
            taken = taken || named(node.mName);
            for (unsigned m = 0; m < node.mNumMeshes; ++m)
            {
                const aiMesh &mesh = *scene.mMeshes[node.mMeshes[m]];
                if (!taken && !named(mesh.mName))
                    continue;
                for (unsigned f = 0; f < mesh.mNumFaces; ++f)
                    for (unsigned k = 0; k < mesh.mFaces[f].mNumIndices && mesh.mFaces[f].mNumIndices == 3; ++k)
                    {
                        const aiVector3D v = transform * mesh.mVertices[mesh.mFaces[f].mIndices[k]];
                        out.emplace_back(v.x, v.y, v.z);
                    }
            }
            for (unsigned c = 0; c < node.mNumChildren; ++c)
                collectSceneTriangles(scene, *node.mChildren[c], transform, taken, names, out);
        }

        /** A glTF, GLB or PLY file's triangles (formats the replay's text parser cannot read). */
        std::vector<Eigen::Vector3d> readSceneTriangles(const std::string &path, const std::vector<std::string> &names)
        {
            Assimp::Importer importer;
            const aiScene *scene = importer.ReadFile(path, aiProcess_Triangulate);
            if (scene == nullptr || scene->mRootNode == nullptr)
                throw std::runtime_error("replay: cannot read mesh " + path);
            std::vector<Eigen::Vector3d> triangles;
            collectSceneTriangles(*scene, *scene->mRootNode, aiMatrix4x4(), names.empty(), names, triangles);
            if (triangles.empty())
                throw std::runtime_error("replay: no triangles selected in " + path);
            return triangles;
        }

        bool endsWith(const std::string &text, const std::string &suffix)
        {
            return text.size() >= suffix.size() &&
                   text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
        }

        std::vector<Eigen::Vector3d> readTriangles(const std::string &path, const std::vector<std::string> &names)
        {
            for (const char *binary : {".glb", ".gltf", ".ply", ".GLB", ".GLTF", ".PLY"})
                if (endsWith(path, binary))
                    return readSceneTriangles(path, names);
            bool taken = names.empty();  // the OBJ object or group being read is selected
            std::ifstream in(path);
            if (!in)
                throw std::runtime_error("replay: cannot open mesh " + path);
            std::vector<Eigen::Vector3d> vertices, triangles;
            std::string line;
            while (std::getline(in, line))
            {
                std::istringstream words(line);
                std::string key;
                words >> key;
                Eigen::Vector3d v;
                if (key == "o" || key == "g")
                {
                    std::string name;
                    std::getline(words >> std::ws, name);
                    taken = names.empty() || std::find(names.begin(), names.end(), name) != names.end();
                }
                else if (key == "vertex" && words >> v.x() >> v.y() >> v.z())
                    triangles.push_back(v);
                else if (key == "v" && words >> v.x() >> v.y() >> v.z())
                    vertices.push_back(v);
                else if (key == "f" && taken)
                {
                    std::vector<int> face;
                    std::string item;
                    while (words >> item)
                        face.push_back(std::stoi(item.substr(0, item.find('/'))));
                    for (std::size_t k = 1; k + 1 < face.size(); ++k)
                        for (int corner : {face[0], face[k], face[k + 1]})
                            triangles.push_back(vertices.at(std::size_t(corner - 1)));
                }
            }
            return triangles;
        }

        /** "RAS" or "LPS" if the model file declares it as 3D Slicer does, else "": in a binary
            STL's 80-byte header up to its first NUL (binary: 84 bytes plus 50 per triangle) or
            an ASCII STL's first line, the first PLY comment with a tag, an OBJ's first run of
            '#' lines. */
        std::string declaredSpace(const std::string &path)
        {
            std::ifstream in(path, std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            std::vector<std::string> candidates;  // the header texts, in the order Slicer reads them
            std::istringstream lines(bytes);
            std::string line;
            if (endsWith(path, ".stl") || endsWith(path, ".STL"))
            {
                std::uint32_t count = 0;
                if (bytes.size() >= 84)
                    std::memcpy(&count, bytes.data() + 80, 4);  // little-endian, as this machine
                const bool binary = bytes.size() >= 84 && bytes.size() == 84 + 50 * std::size_t(count);
                candidates.push_back(
                    binary ? std::string(bytes.c_str(), std::min<std::size_t>(80, std::strlen(bytes.c_str())))
                           : bytes.substr(0, bytes.find('\n')));
            }
            else if (endsWith(path, ".ply") || endsWith(path, ".PLY"))
                while (std::getline(lines, line) && line.rfind("end_header", 0) != 0)
                {
                    if (line.rfind("comment", 0) == 0)
                        candidates.push_back(line);
                }
            else if (endsWith(path, ".obj") || endsWith(path, ".OBJ"))
            {
                std::string run;
                while (std::getline(lines, line) && !line.empty() && line[0] == '#')
                    run += line;
                candidates.push_back(run);
            }
            for (const std::string &text : candidates)
                for (const char *space : {"RAS", "LPS"})
                    if (text.find(std::string("SPACE=") + space) != std::string::npos)
                        return space;
            return "";
        }

        /** A piece of channel: cut by one insert from a start frame. */
        struct Piece
        {
            Eigen::Vector3d p, t, b;  // tip frame where the piece starts
            double length;
            int parent;           // piece the start lies on, -1 for the first
            double parentOffset;  // where on the parent
            double curvature;     // the curvature it was cut with
        };

        /** The frame after moving a signed arc length along the circle of the frame (p, t, b). */
        void roll(double radius, double length, Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &b)
        {
            const Eigen::Vector3d centre = p + radius * b;
            const Eigen::AngleAxisd rotation(length / radius, t.cross(b));
            p = centre + rotation * (p - centre);
            t = rotation * t;
            b = rotation * b;
        }

        /** The same motion for any curvature k >= 0: the rotation by phi = k L about the axis
            t x b through the centre p + b / k, with the displacement written without k in a
            denominator, p + L (sin(phi) / phi) t + L (2 sin^2(phi / 2) / phi) b, so it stays exact
            as k goes to 0; k L = 0 is the translation p + L t (b fixed). */
        void bend(double curvature, double length, Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &b)
        {
            const double phi = curvature * length;
            if (phi == 0.0)
            {
                p += length * t;
                return;
            }
            const double half = std::sin(0.5 * phi);
            p += length * (std::sin(phi) / phi) * t + length * (2.0 * half * half / phi) * b;
            const Eigen::AngleAxisd rotation(phi, t.cross(b));
            t = rotation * t;
            b = rotation * b;
        }

        class Replayer
        {
        public:
            // \e ofSeveral: the plan is one insertion of a plan of several punctures, which
            // reaches only the targets of its own order.
            Replayer(const json &plan, const World &world, bool ofSeveral = false)
              : plan_(plan), world_(world), ofSeveral_(ofSeveral)
            {
                for (const auto &mesh : world_.meshes)
                    chunked_.emplace_back(mesh);
            }

            Report run()
            {
                try
                {
                    runSteps();
                    checkTotals();
                }
                catch (const std::exception &e)
                {
                    fail(std::string("malformed plan: ") + e.what());
                }
                report_.ok = report_.failures.empty();
                return std::move(report_);
            }

        private:
            void fail(const std::string &what)
            {
                report_.failures.push_back(what);
            }

            double tolerance() const
            {
                return 1e-9 * world_.radius;
            }

            void runSteps()
            {
                if (!plan_.at("feasible").get<bool>())
                    return fail("plan is not feasible");
                radius_ = plan_.at("radius").get<double>();
                if (std::abs(radius_ - world_.radius) > 1e-12 * world_.radius)
                    fail("plan radius differs from the problem's");
                p_ = vec(plan_.at("port"));
                t_ = vec(plan_.at("insertion_direction"));
                t0_ = t_;
                b_ = vec(plan_.at("bevel_direction"));
                if (std::abs(t_.norm() - 1) > 1e-9 || std::abs(b_.norm() - 1) > 1e-9 || std::abs(t_.dot(b_)) > 1e-9)
                    fail("insertion and bevel directions are not orthonormal");
                if (std::abs(world_.depth(p_)) > tolerance())
                    fail("port is not on the skin plane");
                if (!(t_.dot(world_.skinNormal) > 0))
                    fail("insertion direction does not point into the tissue");
                if (world_.entryAlongNormal && (t_ - world_.skinNormal).norm() > 1e-9)
                    fail("insertion direction is not the skin normal (ports.direction \"normal\")");
                const auto order = plan_.at("order").get<std::vector<int>>();
                toReach_ = ofSeveral_ ? order.size() : world_.targets.size();
                for (const json &step : plan_.at("steps"))
                    apply(step);
                if (reached_ != order)
                    fail("targets reached in another order than 'order'");
                if (reached_.size() != toReach_)
                    fail("not every target is reached");
                checkLimits();
            }

            /** The problem's clinical limits, each against what the replay measured. */
            void checkLimits()
            {
                const json &limits = world_.limits;
                const double tol = tolerance();
                const Eigen::Vector3d n = world_.skinNormal;
                const double entry = std::atan2(t0_.cross(n).norm(), t0_.dot(n)) * 180.0 / M_PI;
                report_.entryAngleDeg = entry;
                report_.maxArcAngleDeg = largestTurn_ * 180.0 / M_PI;
                report_.maxDepth = deepest_;
                if (limits.contains("max_entry_angle_deg") &&
                    entry > limits["max_entry_angle_deg"].get<double>() + 1e-9)
                    fail("entry angle " + std::to_string(entry) + " deg above limits.max_entry_angle_deg");
                if (limits.contains("max_arc_angle_deg") &&
                    largestTurn_ * 180.0 / M_PI > limits["max_arc_angle_deg"].get<double>() + 1e-9)
                    fail("an insertion sweeps more than limits.max_arc_angle_deg (it turns the heading by " +
                         std::to_string(report_.maxArcAngleDeg) + " deg)");
                if (limits.contains("max_depth") && deepest_ > limits["max_depth"].get<double>() + tol)
                    fail("the path goes deeper than limits.max_depth");
                if (limits.contains("max_insertion_length") &&
                    damage_ > limits["max_insertion_length"].get<double>() + tol)
                    fail("more inserted than limits.max_insertion_length");
                if (limits.contains("max_spins") && turns_ > limits["max_spins"].get<int>())
                    fail("more spins than limits.max_spins");
                if (limits.contains("min_clearance") &&
                    report_.minClearance < limits["min_clearance"].get<double>() - tol)
                    fail("closer to an obstacle than limits.min_clearance");
            }

            void apply(const json &step)
            {
                const std::string action = step.at("action").get<std::string>();
                const std::string name = "steps[" + std::to_string(stepIndex_++) + "]";
                if (action != "insert")
                    insertionTurn_ = 0.0;  // any other step ends an insertion
                if (action == "insert")
                {
                    double curvature = 0.0;
                    if (readCurvature(step, name, curvature))
                        insert(step.at("length").get<double>(), step.value("reaches_target", 0), curvature);
                }
                else if (action == "retract")
                {
                    double curvature = 0.0;
                    if (readCurvature(step, name, curvature))
                        retract(step.at("length").get<double>(), curvature, name);
                }
                else if (action == "spin")
                    spin(step.at("angle_deg").get<double>());
                else
                    fail("unknown action " + action);
            }

            /** The paper's arc of radius R: an absent curvature. */
            double arcCurvature() const
            {
                return 1.0 / radius_;
            }

            /** A step's curvature, 1/R when absent. False (and a failure) when it is not a number
                in [0, 1/R] up to a relative 1e-12; a value below 1/R with a constant-curvature
                needle is a failure too, but the step is replayed with it. */
            bool readCurvature(const json &step, const std::string &name, double &curvature)
            {
                curvature = arcCurvature();
                if (!step.contains("curvature"))
                    return true;
                const json &value = step["curvature"];
                const double slack = 1e-12 * arcCurvature();
                if (!value.is_number() ||
                    !(value.get<double>() >= -slack && value.get<double>() <= arcCurvature() + slack))
                {
                    fail(name + ".curvature: must be in [0, 1/R] (1/R = " + std::to_string(arcCurvature()) + "), not " +
                         value.dump());
                    return false;
                }
                curvature = value.get<double>();
                if (curvature < arcCurvature() - slack && world_.steering != "bounded_curvature")
                    fail(name + ".curvature: " + value.dump() +
                         " is below 1/R, which needs needle.steering \"bounded_curvature\"");
                return true;
            }

            /** Moves the frame along the circle of \e curvature; the paper's arc exactly as the
                replay always has. */
            void move(double curvature, double length, Eigen::Vector3d &p, Eigen::Vector3d &t, Eigen::Vector3d &b) const
            {
                if (curvature == arcCurvature())
                    roll(radius_, length, p, t, b);
                else
                    bend(curvature, length, p, t, b);
            }

            /** The angle a piece turns the heading by. */
            double turn(double curvature, double length) const
            {
                return curvature == arcCurvature() ? length / radius_ : curvature * length;
            }

            void insert(double length, int target, double curvature)
            {
                if (!(length >= 0) || !std::isfinite(length))
                    return fail("insert length not finite and >= 0");
                pieces_.push_back({p_, t_, b_, length, piece_, offset_, curvature});
                insertionTurn_ += turn(curvature, length);
                largestTurn_ = std::max(largestTurn_, insertionTurn_);
                piece_ = int(pieces_.size()) - 1;
                sampleAndCheck(length, curvature);
                offset_ = length;
                damage_ += length;
                if (target > 0)
                {
                    if (target > int(world_.targets.size()))
                        return fail("reaches_target names no target");
                    const double error = (p_ - world_.targets[target - 1]).norm();
                    report_.maxTargetError = std::max(report_.maxTargetError, error);
                    if (error > tolerance())
                        fail("tip misses target " + std::to_string(target) + " by " + std::to_string(error));
                    reached_.push_back(target);
                    if (reached_.size() == toReach_)
                        retractionAtLast_ = retraction_;
                }
            }

            /** Back along the channel: the bevel and the curvature must be as they were when the
                piece was cut. */
            void retract(double length, double curvature, const std::string &name)
            {
                if (!(length >= 0) || !std::isfinite(length))
                    return fail("retract length not finite and >= 0");
                if (piece_ < 0)
                    return fail("retract before any insert");
                // At a piece's start the retraction continues on its parent: for any length once
                // the spin that began the piece has been undone, for any noticeable length (a
                // piece inserted right after another: no spin to undo), and for any length with
                // another curvature than this piece's (the tip is at the end of both).
                const double slack = 1e-12 * arcCurvature();
                const bool spunBack = (b_ - pieces_[piece_].b).norm() > 1e-9;
                const bool otherCurvature = std::abs(curvature - pieces_[piece_].curvature) > slack;
                if (offset_ <= tolerance() && (length > tolerance() || spunBack || otherCurvature) &&
                    pieces_[piece_].parent >= 0)
                {
                    offset_ = pieces_[piece_].parentOffset;  // at a piece's start: continue on its parent
                    piece_ = pieces_[piece_].parent;
                }
                if (length > offset_ + tolerance())
                    return fail("retraction goes past the start of the channel piece");
                const Piece &piece = pieces_[piece_];
                if (std::abs(curvature - piece.curvature) > slack)
                    return fail(name + ".curvature: retracts with curvature " + std::to_string(curvature) +
                                ", not the curvature " + std::to_string(piece.curvature) +
                                " the channel piece was cut with");
                Eigen::Vector3d p = piece.p, t = piece.t, b = piece.b;
                move(piece.curvature, offset_, p, t, b);
                if ((p - p_).norm() > tolerance() || (b - b_).norm() > 1e-9)
                    return fail("retraction with the bevel not as the piece was cut (spin back first)");
                move(piece.curvature, -length, p_, t_, b_);
                offset_ -= length;
                retraction_ += length;
            }

            void spin(double degrees)
            {
                if (!(degrees > -180.0 && degrees <= 180.0))
                    fail("spin angle outside (-180, 180]");
                b_ = Eigen::AngleAxisd(degrees * M_PI / 180.0, t_) * b_;
                report_.turningPoints.push_back(p_);
                ++turns_;
            }

            /** Samples the piece about to be cut, every 1e-3 R at most (and moves the tip to its
                end). The paper's arc steps from sample to sample as the replay always has; any
                other curvature places each sample from the piece's start. */
            void sampleAndCheck(double length, double curvature)
            {
                const int samples = 1 + int(std::ceil(length / (1e-3 * radius_)));
                if (curvature != arcCurvature())
                {
                    for (int i = 0; i <= samples; ++i)
                    {
                        Eigen::Vector3d p = p_, t = t_, b = b_;
                        bend(curvature, length * (double(i) / samples), p, t, b);
                        checkPoint(p);
                    }
                    bend(curvature, length, p_, t_, b_);
                    return;
                }
                Eigen::Vector3d p = p_, t = t_, b = b_;
                for (int i = 0; i <= samples; ++i)
                {
                    if (i > 0)
                        roll(radius_, length / samples, p, t, b);
                    checkPoint(p);
                }
                p_ = p;
                t_ = t;
                b_ = b;
            }

            void checkPoint(const Eigen::Vector3d &p)
            {
                const double tol = tolerance();
                deepest_ = std::max(deepest_, world_.depth(p));
                if (world_.depth(p) < -tol && !flagged_[0]++)
                    fail("path leaves the tissue through the skin plane");
                if (world_.hasTissue &&
                    ((p.array() < world_.tissueMin.array() - tol).any() ||
                     (p.array() > world_.tissueMax.array() + tol).any()) &&
                    !flagged_[1]++)
                    fail("path leaves the tissue box");
                const double rho = world_.needleRadius;
                auto own = [](const std::vector<double> &clearances, std::size_t i) {
                    return i < clearances.size() ? clearances[i] : 0.0;
                };
                for (std::size_t k = 0; k < world_.spheres.size(); ++k)
                {
                    const auto &sphere = world_.spheres[k];
                    checkClearance((p - sphere.first).norm() - sphere.second - rho - own(world_.sphereClearances, k),
                                   "a sphere");
                }
                for (std::size_t k = 0; k < world_.boxes.size(); ++k)
                {
                    const auto &box = world_.boxes[k];
                    checkClearance(boxDistance(p, box.first, box.second) - rho - own(world_.boxClearances, k), "a box");
                }
                for (std::size_t k = 0; k < world_.meshes.size(); ++k)
                {
                    const bool shell = k < world_.meshShells.size() && world_.meshShells[k];
                    const double d = meshDistance(p, chunked_[k]);
                    checkClearance((!shell && insideChunkedMesh(p, chunked_[k]) ? -d : d) - rho -
                                       own(world_.meshClearances, k),
                                   "a mesh");
                }
            }

            void checkClearance(double clearance, const char *what)
            {
                report_.minClearance = std::min(report_.minClearance, clearance);
                if (clearance <= 0 && !flagged_[2]++)
                    fail(std::string("the needle touches ") + what + " obstacle");
            }

            void checkTotals()
            {
                const double tol = 1e-9 * std::max(1.0, damage_);
                if (std::abs(plan_.at("tissue_damage").get<double>() - damage_) > tol)
                    fail("tissue_damage is not the sum of the insert lengths");
                if (std::abs(plan_.at("retraction_length").get<double>() - retractionAtLast_) > tol)
                    fail("retraction_length is not the retraction before the last target");
                if (plan_.at("turns").get<int>() != turns_)
                    fail("turns is not the number of spins");
                if (plan_.at("punctures").get<int>() != 1)
                    fail("punctures is not 1");
                report_.tissueDamage = damage_;
                report_.retractionLength = retractionAtLast_;
                report_.turns = turns_;
            }

            const json &plan_;
            const World &world_;
            bool ofSeveral_{false};
            std::size_t toReach_{0};  // the targets the plan must reach: all, or its own order's
            Report report_;
            double radius_{1.0};
            Eigen::Vector3d p_, t_, b_;
            std::vector<Piece> pieces_;
            int piece_{-1};
            double offset_{0.0};
            std::vector<int> reached_;
            double damage_{0.0}, retraction_{0.0}, retractionAtLast_{0.0};
            int turns_{0};
            int flagged_[3]{0, 0, 0};
            std::vector<ChunkedMesh> chunked_;  // world_.meshes, chunked
            Eigen::Vector3d t0_{Eigen::Vector3d::UnitZ()};
            double insertionTurn_{0.0};  // heading turn of the insertion under way (its insert steps so far)
            double largestTurn_{0.0};    // the largest heading turn of one insertion
            int stepIndex_{0};
            double deepest_{-1e300};
        };

        /** A plan of several punctures: each insertion replayed on its own from its port
            (every limit per puncture but max_insertion_length, which bounds the total), then
            the totals as sums, the order puncture by puncture and every target exactly once. */
        Report replaySeveral(const json &plan, const World &world)
        {
            Report all;
            all.maxDepth = -1e300;
            World each = world;
            each.limits.erase("max_insertion_length");
            std::vector<int> order;
            const json &insertions = plan.at("insertions");
            for (std::size_t k = 0; k < insertions.size(); ++k)
            {
                json one = insertions[k];
                one["feasible"] = true;
                one["radius"] = plan.at("radius");
                one["punctures"] = 1;
                Report r = Replayer(one, each, true).run();
                for (const std::string &f : r.failures)
                    all.failures.push_back("insertions[" + std::to_string(k) + "]: " + f);
                all.maxTargetError = std::max(all.maxTargetError, r.maxTargetError);
                all.minClearance = std::min(all.minClearance, r.minClearance);
                all.tissueDamage += r.tissueDamage;
                all.retractionLength += r.retractionLength;
                all.turns += r.turns;
                all.entryAngleDeg = std::max(all.entryAngleDeg, r.entryAngleDeg);
                all.maxArcAngleDeg = std::max(all.maxArcAngleDeg, r.maxArcAngleDeg);
                all.maxDepth = std::max(all.maxDepth, r.maxDepth);
                all.turningPoints.insert(all.turningPoints.end(), r.turningPoints.begin(), r.turningPoints.end());
                const auto own = one.at("order").get<std::vector<int>>();
                order.insert(order.end(), own.begin(), own.end());
            }
            auto fail = [&all](const std::string &what) { all.failures.push_back(what); };
            if (plan.at("punctures").get<std::size_t>() != insertions.size() || insertions.size() < 2)
                fail("punctures is not the number of insertions (at least 2)");
            if (plan.at("order").get<std::vector<int>>() != order)
                fail("order is not the insertions' orders one after the other");
            std::vector<int> sorted = order, every(world.targets.size());
            std::sort(sorted.begin(), sorted.end());
            std::iota(every.begin(), every.end(), 1);
            if (sorted != every)
                fail("the punctures do not reach every target exactly once");
            const double tol = 1e-9 * std::max(1.0, all.tissueDamage);
            if (std::abs(plan.at("tissue_damage").get<double>() - all.tissueDamage) > tol)
                fail("tissue_damage is not the sum of the insertions' insert lengths");
            if (std::abs(plan.at("retraction_length").get<double>() - all.retractionLength) > tol)
                fail("retraction_length is not the sum of the insertions' retractions");
            if (plan.at("turns").get<int>() != all.turns)
                fail("turns is not the sum of the insertions' spins");
            if (world.limits.contains("max_insertion_length") &&
                all.tissueDamage > world.limits["max_insertion_length"].get<double>() + 1e-9 * world.radius)
                fail("more inserted in total than limits.max_insertion_length");
            all.ok = all.failures.empty();
            return all;
        }
    }  // namespace

    namespace
    {
        /** The targets a problem takes from a Slicer markups file: its control points (or those
            targets.points names, by label or number from 1), from the file's coordinate system
            (LPS unless it says RAS) to the problem's (RAS unless it says LPS). */
        std::vector<Eigen::Vector3d> markupsTargets(const json &targets, const std::string &problemFrame,
                                                    const std::string &baseDirectory)
        {
            const std::string file = targets.at("markups").get<std::string>();
            const json markup = readJson(file.front() == '/' ? file : baseDirectory + "/" + file).at("markups").at(0);
            const bool flip = markup.value("coordinateSystem", std::string("LPS")) != problemFrame;
            std::vector<std::pair<std::string, Eigen::Vector3d>> points;
            for (const json &c : markup.at("controlPoints"))
            {
                Eigen::Vector3d p = vec(c.at("position"));
                if (flip)
                    p.head<2>() = -p.head<2>();  // RAS <-> LPS
                points.emplace_back(c.at("label").get<std::string>(), p);
            }
            if (!targets.contains("points"))
            {
                std::vector<Eigen::Vector3d> all;
                for (const auto &point : points)
                    all.push_back(point.second);
                return all;
            }
            std::vector<Eigen::Vector3d> chosen;
            for (const json &pick : targets.at("points"))
            {
                if (pick.is_number_integer())
                    chosen.push_back(points.at(pick.get<std::size_t>() - 1).second);
                else
                    for (const auto &point : points)
                        if (point.first == pick.get<std::string>())
                            chosen.push_back(point.second);
            }
            return chosen;
        }
    }  // namespace

    World worldFromProblem(const json &problem, const std::string &baseDirectory)
    {
        World world;
        world.radius = problem.at("needle").at("radius").get<double>();
        const json &ports = problem.at("ports");
        if (ports.contains("origin"))
        {
            world.skinOrigin = vec(ports.at("origin"));
            world.skinNormal = vec(ports.at("u")).cross(vec(ports.at("v"))).normalized();
        }
        else
            world.skinOrigin = Eigen::Vector3d(0.0, 0.0, ports.at("z").get<double>());
        world.entryAlongNormal = ports.value("direction", std::string("free")) == "normal";
        const json &targets = problem.at("targets");
        if (targets.is_object())
            world.targets = markupsTargets(targets, problem.value("frame", std::string("RAS")), baseDirectory);
        else
            for (const json &t : targets)
                world.targets.push_back(vec(t));
        if (problem.contains("tissue"))
        {
            world.hasTissue = true;
            world.tissueMin = vec(problem["tissue"].at("min"));
            world.tissueMax = vec(problem["tissue"].at("max"));
        }
        world.needleRadius = 0.5 * problem.at("needle").value("diameter", 0.0);
        world.steering = problem.at("needle").value("steering", std::string("constant_curvature"));
        world.limits = problem.value("limits", json::object());
        for (const json &o : problem.value("obstacles", json::array()))
        {
            const double clearance = o.value("clearance", 0.0);
            if (o.at("type") == "sphere")
            {
                world.spheres.emplace_back(vec(o.at("center")), o.at("radius").get<double>());
                world.sphereClearances.push_back(clearance);
            }
            else if (o.at("type") == "box")
            {
                world.boxes.emplace_back(vec(o.at("min")), vec(o.at("max")));
                world.boxClearances.push_back(clearance);
            }
            else if (o.at("type") == "mesh")
            {
                const std::string file = o.at("file").get<std::string>();
                std::vector<Eigen::Vector3d> triangles =
                    readTriangles(file.front() == '/' ? file : baseDirectory + "/" + file,
                                  o.value("meshes", std::vector<std::string>{}));
                // p = T (s F p_file), F turning a file that declares another frame into the problem's
                const std::string fileSpace = declaredSpace(file.front() == '/' ? file : baseDirectory + "/" + file);
                if (!fileSpace.empty() && fileSpace != problem.value("frame", std::string("RAS")))
                    for (Eigen::Vector3d &v : triangles)
                        v = Eigen::Vector3d(-v.x(), -v.y(), v.z());
                const double scale = o.value("scale", 1.0);
                Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
                if (o.contains("transform"))
                    for (int r = 0; r < 4; ++r)
                        for (int c = 0; c < 4; ++c)
                            transform(r, c) = o["transform"].at(std::size_t(r)).at(std::size_t(c)).get<double>();
                for (Eigen::Vector3d &v : triangles)
                    v = transform.topLeftCorner<3, 3>() * (scale * v) + transform.topRightCorner<3, 1>();
                world.meshes.push_back(std::move(triangles));
                world.meshShells.push_back(o.value("surface", std::string("solid")) == "shell");
                world.meshClearances.push_back(clearance);
            }
        }
        return world;
    }

    World worldFromProblemFile(const std::string &path)
    {
        const std::size_t slash = path.find_last_of('/');
        return worldFromProblem(readJson(path), slash == std::string::npos ? "." : path.substr(0, slash));
    }

    std::string Report::summary() const
    {
        std::ostringstream out;
        for (const std::string &f : failures)
            out << f << "\n";
        return out.str();
    }

    Report replayPlan(const json &plan, const World &world)
    {
        if (plan.value("feasible", false) && plan.contains("insertions"))
        {
            try
            {
                return replaySeveral(plan, world);
            }
            catch (const std::exception &e)
            {
                Report malformed;
                malformed.failures.push_back(std::string("malformed plan: ") + e.what());
                return malformed;
            }
        }
        return Replayer(plan, world).run();
    }

    Report replayPlanFile(const std::string &planPath, const World &world)
    {
        return replayPlan(readJson(planPath), world);
    }
}  // namespace replay
