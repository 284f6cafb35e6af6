#include "needleplan/plan/MeshWriter.h"

#include <Eigen/Geometry>
#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>

namespace needleplan
{
    namespace
    {
        /** assimp's export format id for the path's extension ("plyb", "stlb": the binary
            writers), or null. */
        const char *formatFor(const std::string &path)
        {
            std::string ext = std::filesystem::path(path).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
            if (ext == ".ply")
                return "plyb";
            if (ext == ".stl")
                return "stlb";
            return nullptr;
        }

        aiVector3D toAi(const Eigen::Vector3d &v)
        {
            return {ai_real(v.x()), ai_real(v.y()), ai_real(v.z())};
        }

        /** Area-weighted vertex normals: the STL writer averages a face's vertex normals into
            the face normal, and viewers shade PLY with them. */
        std::vector<Eigen::Vector3d> vertexNormals(const TriangleMesh &mesh)
        {
            std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
            for (const Eigen::Vector3i &t : mesh.triangles)
            {
                const Eigen::Vector3d n =
                  (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
                for (int k = 0; k < 3; ++k)
                    normals[t[k]] += n;
            }
            for (Eigen::Vector3d &n : normals)
                n = n.stableNormalized();  // zero stays zero
            return normals;
        }

        /** One mesh under the root node, with the one material exporters expect. The scene
            owns (and its destructor frees) everything allocated here. */
        std::unique_ptr<aiScene> sceneOf(const TriangleMesh &mesh)
        {
            auto scene = std::make_unique<aiScene>();
            scene->mRootNode = new aiNode();
            scene->mRootNode->mMeshes = new unsigned[1]{0};
            scene->mRootNode->mNumMeshes = 1;
            scene->mMaterials = new aiMaterial *[1] { new aiMaterial() };
            scene->mNumMaterials = 1;
            scene->mMeshes = new aiMesh *[1] { new aiMesh() };
            scene->mNumMeshes = 1;
            aiMesh &m = *scene->mMeshes[0];
            m.mMaterialIndex = 0;
            m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
            m.mNumVertices = unsigned(mesh.vertices.size());
            m.mVertices = new aiVector3D[m.mNumVertices];
            m.mNormals = new aiVector3D[m.mNumVertices];
            const std::vector<Eigen::Vector3d> normals = vertexNormals(mesh);
            for (unsigned i = 0; i < m.mNumVertices; ++i)
            {
                m.mVertices[i] = toAi(mesh.vertices[i]);
                m.mNormals[i] = toAi(normals[i]);
            }
            m.mNumFaces = unsigned(mesh.triangles.size());
            m.mFaces = new aiFace[m.mNumFaces];
            for (unsigned f = 0; f < m.mNumFaces; ++f)
            {
                m.mFaces[f].mNumIndices = 3;
                m.mFaces[f].mIndices = new unsigned[3];
                for (int k = 0; k < 3; ++k)
                    m.mFaces[f].mIndices[k] = unsigned(mesh.triangles[f][k]);
            }
            return scene;
        }

        void check(const TriangleMesh &mesh, const std::string &path)
        {
            if (mesh.triangles.empty())
                throw MeshError("mesh file '" + path + "': no triangles to write");
            for (const Eigen::Vector3d &v : mesh.vertices)
                if (!v.allFinite())
                    throw MeshError("mesh file '" + path + "': a vertex to write is not finite");
            const int n = int(mesh.vertices.size());
            for (const Eigen::Vector3i &t : mesh.triangles)
                if ((t.array() < 0).any() || (t.array() >= n).any())
                    throw MeshError("mesh file '" + path + "': a triangle to write names no vertex");
        }

        /** \e bytes of a binary PLY or STL file with \e space's tag where 3D Slicer reads it:
            a comment line after the PLY header's format line, or the STL's 80-byte header. */
        std::string withCoordinateSystem(std::string bytes, const std::string &format, CoordinateSystem space,
                                         const std::string &path)
        {
            const std::string tag = coordinateSystemTag(space);
            if (format == "plyb")
            {
                const std::size_t formatLine = bytes.find("\nformat ");
                const std::size_t lineEnd = bytes.find('\n', formatLine + 1);
                if (formatLine == std::string::npos || lineEnd == std::string::npos)
                    throw MeshError("mesh file '" + path + "': assimp wrote a PLY header without a format line");
                bytes.insert(lineEnd + 1, "comment " + tag + "\n");
                return bytes;
            }
            constexpr std::size_t kStlHeaderBytes = 80;
            std::string header = "needleplan output. " + tag;  // never "solid ...": that is ASCII STL
            header.resize(kStlHeaderBytes, ' ');
            if (bytes.size() < kStlHeaderBytes)
                throw MeshError("mesh file '" + path + "': assimp wrote an STL file without its header");
            bytes.replace(0, kStlHeaderBytes, header);
            return bytes;
        }

        MeshError unwritable(const std::string &path, std::string why)
        {
            std::replace(why.begin(), why.end(), '\n', ' ');
            return MeshError("mesh file '" + path + "': cannot be written" + (why.empty() ? "" : ": " + why));
        }
    }  // namespace

    void writeMeshFile(const TriangleMesh &mesh, const std::string &path, std::optional<CoordinateSystem> space)
    {
        const char *format = formatFor(path);
        if (format == nullptr)
            throw MeshError("mesh file '" + path + "': must end in .ply or .stl to be written");
        check(mesh, path);
        const std::unique_ptr<aiScene> scene = sceneOf(mesh);
        Assimp::Exporter exporter;
        const aiExportDataBlob *blob = exporter.ExportToBlob(scene.get(), format);
        if (blob == nullptr)
            throw unwritable(path, exporter.GetErrorString());
        std::string bytes(static_cast<const char *>(blob->data), blob->size);
        if (space)
            bytes = withCoordinateSystem(std::move(bytes), format, *space, path);
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        if (!out || !out.write(bytes.data(), std::streamsize(bytes.size())) || !out.flush())
            throw unwritable(path, "");
    }
}  // namespace needleplan
