#include "needleplan/plan/MeshReader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace needleplan
{
    namespace
    {
        /** Collects the selected triangles, merging vertices at identical positions (assimp
            merges only within one mesh, and STL repeats every vertex per face): a std::map,
            so n log n for the 10^5-triangle atlas organs. */
        class MeshBuilder
        {
        public:
            MeshBuilder(const std::string &path, const MeshImport &import)
              : path_(path), import_(import), found_(import.names.size(), false)
              , placed_(import.scale != 1.0 || !import.transform.isIdentity(0.0))
            {
            }

            /** Adds \e node's meshes if it or an ancestor (\e selected) or the mesh is named. */
            void addNode(const aiScene &scene, const aiNode &node, const aiMatrix4x4 &parent, bool selected)
            {
                const aiMatrix4x4 transform = parent * node.mTransformation;
                selected = wanted(node.mName) || selected;
                for (unsigned m = 0; m < node.mNumMeshes; ++m)
                {
                    const aiMesh &mesh = *scene.mMeshes[node.mMeshes[m]];
                    if (wanted(mesh.mName) || selected)
                        addMesh(mesh, transform);
                }
                for (unsigned c = 0; c < node.mNumChildren; ++c)
                    addNode(scene, *node.mChildren[c], transform, selected);
            }

            /** The index of a requested name that matched nothing, or names.size(). */
            std::size_t firstUnknown() const
            {
                for (std::size_t i = 0; i < found_.size(); ++i)
                    if (!found_[i])
                        return i;
                return found_.size();
            }

            TriangleMesh take()
            {
                return std::move(mesh_);
            }

        private:
            /** True if \e name is requested (marking it found), or if nothing is (all wanted). */
            bool wanted(const aiString &name)
            {
                bool hit = import_.names.empty();
                for (std::size_t i = 0; i < import_.names.size(); ++i)
                    if (import_.names[i] == name.C_Str())
                        hit = found_[i] = true;
                return hit;
            }

            void addMesh(const aiMesh &mesh, const aiMatrix4x4 &transform)
            {
                for (unsigned f = 0; f < mesh.mNumFaces; ++f)
                {
                    const aiFace &face = mesh.mFaces[f];
                    if (face.mNumIndices != 3)
                        throw MeshError("mesh file '" + path_ + "': has points or lines, not only triangles");
                    Eigen::Vector3i triangle;
                    for (int k = 0; k < 3; ++k)
                        triangle[k] = vertexIndex(transform * mesh.mVertices[face.mIndices[k]]);
                    mesh_.triangles.push_back(triangle);
                }
            }

            /** The problem's coordinates of a file vertex: T (s v), left as read when neither is
                set, so that meshes without them keep every bit. */
            std::array<double, 3> place(const aiVector3D &v) const
            {
                if (!placed_)
                    return {double(v.x), double(v.y), double(v.z)};
                const Eigen::Vector4d p = import_.transform * Eigen::Vector4d(import_.scale * double(v.x),
                                                                              import_.scale * double(v.y),
                                                                              import_.scale * double(v.z), 1.0);
                return {p.x(), p.y(), p.z()};
            }

            int vertexIndex(const aiVector3D &v)
            {
                const std::array<double, 3> key = place(v);
                const auto found = index_.find(key);
                if (found != index_.end())
                    return found->second;
                mesh_.vertices.emplace_back(key[0], key[1], key[2]);
                const int index = int(mesh_.vertices.size()) - 1;
                index_.emplace(key, index);
                return index;
            }

            std::string path_;
            const MeshImport &import_;
            std::vector<bool> found_;  // per requested name
            bool placed_;              // a scale or transform to apply
            TriangleMesh mesh_;
            std::map<std::array<double, 3>, int> index_;
        };

        /** Every node and mesh name of the file, once each, in file order. */
        void collectNames(const aiScene &scene, const aiNode &node, std::vector<std::string> &names,
                          std::set<std::string> &seen)
        {
            auto add = [&](const aiString &name) {
                if (name.length > 0 && seen.insert(name.C_Str()).second)
                    names.push_back(name.C_Str());
            };
            add(node.mName);
            for (unsigned m = 0; m < node.mNumMeshes; ++m)
                add(scene.mMeshes[node.mMeshes[m]]->mName);
            for (unsigned c = 0; c < node.mNumChildren; ++c)
                collectNames(scene, *node.mChildren[c], names, seen);
        }

        /** The error for an unknown name: all the file's names, on one line however many. */
        UnknownMeshName unknownName(const std::string &path, const aiScene &scene, const MeshImport &import,
                                    std::size_t index)
        {
            std::vector<std::string> names;
            std::set<std::string> seen;
            collectNames(scene, *scene.mRootNode, names, seen);
            std::string list;
            for (const std::string &name : names)
                list += (list.empty() ? "'" : ", '") + name + "'";
            std::string what = "mesh file '" + path + "': has no mesh or node named '" + import.names[index] +
                               "' (it has " + (list.empty() ? "no named ones" : list) + ")";
            for (char &c : what)
                if (c == '\n' || c == '\r')
                    c = ' ';
            return UnknownMeshName(what, index);
        }

        std::string lowerCase(std::string text)
        {
            std::transform(text.begin(), text.end(), text.begin(),
                           [](unsigned char c) { return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
            return text;
        }

        /** Every element a PLY header declares takes a byte at least, in text or binary:
            assimp would read a header's count of two billion from a file of a few hundred bytes
            for minutes and gigabytes. */
        void requireRoomForElements(const std::string &path, const std::string &header, std::size_t headerBytes)
        {
            std::error_code ec;
            const std::uintmax_t size = std::filesystem::file_size(path, ec);
            const std::uintmax_t body = ec || size < headerBytes ? 0 : size - headerBytes;
            std::istringstream lines(header);
            std::string line;
            double declared = 0.0;
            while (std::getline(lines, line))
            {
                std::istringstream words(line);
                std::string keyword, name;
                double count = 0.0;
                if (words >> keyword >> name >> count && keyword == "element")
                    declared += count;
            }
            if (declared > double(body))
                throw MeshError("mesh file '" + path + "': cannot be read: its PLY header declares " +
                                std::to_string((unsigned long long)declared) + " elements, more than the " +
                                std::to_string(body) + " bytes after it can hold");
        }

        /** assimp 5.2's PLY reader never returns on a header without end_header. It takes a file
            for PLY by its extension or by "ply" in any case at its start (as "PLY" too). */
        void requireCompletePlyHeader(const std::string &path)
        {
            std::ifstream in(path, std::ios::binary);
            // A header is text lines; a megabyte holds any real one.
            std::string header(std::size_t(1) << 20, '\0');
            in.read(header.data(), std::streamsize(header.size()));
            header = lowerCase(header.substr(0, std::size_t(in.gcount())));
            const std::size_t start = header.find_first_not_of(" \t\r\n");
            const bool ply = lowerCase(std::filesystem::path(path).extension().string()) == ".ply" ||
                             (start != std::string::npos && header.compare(start, 3, "ply") == 0);
            const std::size_t end = header.find("end_header");
            if (ply && end == std::string::npos)
                throw MeshError("mesh file '" + path + "': cannot be read: a PLY header without end_header");
            if (ply)
            {
                // The body starts after the end_header line.
                const std::size_t lineEnd = header.find('\n', end);
                requireRoomForElements(path, header.substr(0, end),
                                       lineEnd == std::string::npos ? header.size() : lineEnd + 1);
            }
        }

        /** The file's own data, before assimp's post-processing, which crashes on some broken
            files (a truncated PLY leaves faces without vertices) and hides others (joining
            vertices drops a NaN one). assimp's validation has checked the indices' range. */
        void requireSoundData(const std::string &path, const aiScene &scene)
        {
            for (unsigned m = 0; m < scene.mNumMeshes; ++m)
            {
                const aiMesh &mesh = *scene.mMeshes[m];
                for (unsigned v = 0; v < mesh.mNumVertices; ++v)
                {
                    const aiVector3D &p = mesh.mVertices[v];
                    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                        throw MeshError("mesh file '" + path + "': has a non-finite vertex");
                }
                for (unsigned f = 0; f < mesh.mNumFaces; ++f)
                    if (mesh.mFaces[f].mNumIndices == 0)
                        throw MeshError("mesh file '" + path + "': cannot be read: a face without vertices");
            }
        }

        /** The first \e bytes bytes of the file at \e path (fewer if it is shorter). */
        std::string fileStart(const std::string &path, std::size_t bytes)
        {
            std::ifstream in(path, std::ios::binary);
            std::string start(bytes, '\0');
            in.read(start.data(), std::streamsize(start.size()));
            start.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
            return start;
        }

        /** The comment lines an OBJ file begins with, as VTK's reader (3D Slicer's) keeps them:
            an unbroken run of lines starting with '#' from the first line. */
        std::string leadingComments(const std::string &text)
        {
            std::istringstream lines(text);
            std::string line, kept;
            while (std::getline(lines, line) && !line.empty() && line[0] == '#')
                kept += line + '\n';
            return kept;
        }

        /** The first of a PLY header's comments that declares a coordinate system (3D Slicer
            takes that one), or none. */
        std::string firstTaggedComment(const std::string &header)
        {
            std::istringstream lines(header.substr(0, header.find("end_header")));
            std::string line;
            while (std::getline(lines, line))
                if (line.rfind("comment", 0) == 0 && declaredCoordinateSystem(line))
                    return line;
            return {};
        }

        /** An STL file's header as VTK's reader (3D Slicer's) gives it: a binary file's 80 bytes
            up to the first NUL, an ASCII file's whole first line. A file is binary when its size
            is 84 bytes plus 50 per triangle its header counts, as assimp decides. */
        std::string stlHeader(const std::string &path, std::size_t textBytes)
        {
            constexpr std::size_t kHeaderBytes = 80, kTriangleBytes = 50;
            const std::string start = fileStart(path, textBytes);
            std::error_code ec;
            const std::uintmax_t size = std::filesystem::file_size(path, ec);
            if (!ec && start.size() >= kHeaderBytes + 4)
            {
                std::uint32_t triangles = 0;
                for (int k = 3; k >= 0; --k)  // little-endian
                    triangles = triangles << 8 | std::uint32_t((unsigned char)start[kHeaderBytes + std::size_t(k)]);
                if (size == kHeaderBytes + 4 + kTriangleBytes * std::uintmax_t(triangles))
                {
                    const std::string header = start.substr(0, kHeaderBytes);
                    return header.substr(0, header.find('\0'));
                }
            }
            return start.substr(0, start.find('\n'));
        }

        /** The part of a model file where 3D Slicer writes and reads its SPACE tag. */
        std::string coordinateSystemHeader(const std::string &path)
        {
            const std::string ext = lowerCase(std::filesystem::path(path).extension().string());
            // A header is text lines; a megabyte holds any real one.
            constexpr std::size_t kTextHeaderBytes = std::size_t(1) << 20;
            if (ext == ".stl")
                return stlHeader(path, kTextHeaderBytes);
            if (ext == ".ply")
                return firstTaggedComment(fileStart(path, kTextHeaderBytes));
            if (ext == ".obj")
                return leadingComments(fileStart(path, kTextHeaderBytes));
            return {};
        }

        /** \e import with the file's declared coordinate system converted into its frame: the
            axis flip applied to the file's coordinates, before the scale (which it commutes
            with) and the transform. */
        MeshImport inImportFrame(const std::string &path, MeshImport import)
        {
            const std::optional<CoordinateSystem> declared = meshFileCoordinateSystem(path);
            if (import.frame && declared && *declared != *import.frame)
                import.transform = import.transform * Eigen::Vector4d(-1.0, -1.0, 1.0, 1.0).asDiagonal();
            return import;
        }

        MeshError unreadable(const std::string &path, const Assimp::Importer &importer)
        {
            std::string why = importer.GetErrorString();
            for (char &c : why)
                if (c == '\n' || c == '\r')
                    c = ' ';
            return MeshError("mesh file '" + path + "': cannot be read" + (why.empty() ? "" : ": " + why));
        }
    }  // namespace

    std::optional<CoordinateSystem> meshFileCoordinateSystem(const std::string &path)
    {
        return declaredCoordinateSystem(coordinateSystemHeader(path));
    }

    TriangleMesh readMeshFile(const std::string &path, const MeshImport &requested)
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            throw MeshError("mesh file '" + path + "': does not exist or is not a file");
        if (std::filesystem::file_size(path, ec) == 0 && !ec)  // assimp would say it finds no reader
            throw MeshError("mesh file '" + path + "': is empty");
        requireCompletePlyHeader(path);
        Assimp::Importer importer;
        const aiScene *scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
        // assimp flags a scene without meshes (a glTF of empty nodes) as incomplete: it has no triangles.
        if (scene != nullptr && scene->mRootNode != nullptr && scene->mNumMeshes == 0)
            throw MeshError("mesh file '" + path + "': has no triangles");
        if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
            throw unreadable(path, importer);
        requireSoundData(path, *scene);
        scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
        if (scene == nullptr)
            throw unreadable(path, importer);
        const MeshImport import = inImportFrame(path, requested);
        MeshBuilder builder(path, import);
        builder.addNode(*scene, *scene->mRootNode, aiMatrix4x4(), false);
        if (const std::size_t unknown = builder.firstUnknown(); unknown < import.names.size())
            throw unknownName(path, *scene, import, unknown);
        TriangleMesh mesh = builder.take();
        if (mesh.triangles.empty())
            throw MeshError("mesh file '" + path + "': has no triangles");
        for (const Eigen::Vector3d &v : mesh.vertices)
            if (!v.allFinite())
                throw MeshError("mesh file '" + path + "': has a non-finite vertex");
        if (import.surface == MeshSurface::Solid)
            if (const std::size_t open = mesh.openEdges())
                throw MeshError("mesh file '" + path + "': is not a closed surface (" + std::to_string(open) +
                                " edges not shared by exactly two triangles); use \"surface\": \"shell\"");
        return mesh;
    }
}  // namespace needleplan
