#include "needleplan/plan/MeshReader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <filesystem>
#include <map>

namespace needleplan
{
    namespace
    {
        /** Collects triangles, merging vertices at identical positions (assimp merges only
            within one mesh, and STL repeats every vertex per face). */
        class MeshBuilder
        {
        public:
            explicit MeshBuilder(const std::string &path) : path_(path)
            {
            }

            void addNode(const aiScene &scene, const aiNode &node, const aiMatrix4x4 &parent)
            {
                const aiMatrix4x4 transform = parent * node.mTransformation;
                for (unsigned m = 0; m < node.mNumMeshes; ++m)
                    addMesh(*scene.mMeshes[node.mMeshes[m]], transform);
                for (unsigned c = 0; c < node.mNumChildren; ++c)
                    addNode(scene, *node.mChildren[c], transform);
            }

            TriangleMesh take()
            {
                return std::move(mesh_);
            }

        private:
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

            int vertexIndex(const aiVector3D &v)
            {
                const std::array<double, 3> key{double(v.x), double(v.y), double(v.z)};
                const auto found = index_.find(key);
                if (found != index_.end())
                    return found->second;
                mesh_.vertices.emplace_back(key[0], key[1], key[2]);
                const int index = int(mesh_.vertices.size()) - 1;
                index_.emplace(key, index);
                return index;
            }

            std::string path_;
            TriangleMesh mesh_;
            std::map<std::array<double, 3>, int> index_;
        };
    }  // namespace

    TriangleMesh readMeshFile(const std::string &path)
    {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            throw MeshError("mesh file '" + path + "': does not exist or is not a file");
        Assimp::Importer importer;
        const aiScene *scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
        if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        {
            std::string why = importer.GetErrorString();
            for (char &c : why)
                if (c == '\n' || c == '\r')
                    c = ' ';
            throw MeshError("mesh file '" + path + "': cannot be read" + (why.empty() ? "" : ": " + why));
        }
        MeshBuilder builder(path);
        builder.addNode(*scene, *scene->mRootNode, aiMatrix4x4());
        TriangleMesh mesh = builder.take();
        if (mesh.triangles.empty())
            throw MeshError("mesh file '" + path + "': has no triangles");
        for (const Eigen::Vector3d &v : mesh.vertices)
            if (!v.allFinite())
                throw MeshError("mesh file '" + path + "': has a non-finite vertex");
        if (const std::size_t open = mesh.openEdges())
            throw MeshError("mesh file '" + path + "': is not a closed surface (" + std::to_string(open) +
                            " edges not shared by exactly two triangles)");
        return mesh;
    }
}  // namespace needleplan
