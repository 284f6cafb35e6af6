#ifndef NEEDLEPLAN_PLAN_MESH_READER_H
#define NEEDLEPLAN_PLAN_MESH_READER_H

#include "needleplan/geometry/TriangleMesh.h"
#include "needleplan/plan/CoordinateSystem.h"

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace needleplan
{
    /** \brief Raised for a mesh file that cannot be used; what() is one line naming the file. */
    class MeshError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** \brief Raised when a requested mesh or node name is not in the file; what() lists the
        names the file has, on one line. */
    class UnknownMeshName : public MeshError
    {
    public:
        /** \brief \e what for the requested name at \e index. */
        UnknownMeshName(const std::string &what, std::size_t index) : MeshError(what), index_(index)
        {
        }
        /** \brief Which of MeshImport::names is unknown. */
        std::size_t index() const
        {
            return index_;
        }

    private:
        std::size_t index_;
    };

    /** \brief What to take from a mesh file and where to put it. */
    struct MeshImport
    {
        /** \brief Names of meshes or nodes to take (a node brings every mesh under it); empty: all. */
        std::vector<std::string> names;
        /** \brief Scale s (> 0) applied to the file's coordinates first. */
        double scale{1.0};
        /** \brief Transform T applied after the scale: p = T (s p_file); affine, invertible. */
        Eigen::Matrix4d transform{Eigen::Matrix4d::Identity()};
        /** \brief Solid: the surface must be closed; Shell: it may be open. */
        MeshSurface surface{MeshSurface::Solid};
        /** \brief The frame to read into (the problem's): a file that declares its coordinate
            system as 3D Slicer writes it (meshFileCoordinateSystem()) is converted from it into
            this one first, before the scale and the transform. Unset, or a file that declares
            none: the file's coordinates are taken as they are. */
        std::optional<CoordinateSystem> frame;
    };

    /** \brief The coordinate system a model file declares as 3D Slicer writes and reads it:
        "SPACE=RAS" or "SPACE=LPS" in an STL file's header (a binary file's 80 bytes up to the
        first NUL, an ASCII file's first line), in the first comment of a PLY header that has
        one, or in the unbroken run of comment lines an OBJ file begins with; none for another
        format or without the tag. */
    std::optional<CoordinateSystem> meshFileCoordinateSystem(const std::string &path);

    /** \brief Reads a triangle mesh (STL, OBJ, PLY, glTF/GLB or any format assimp reads) with
        every node transform applied, converted into \e import's frame where the file declares
        its own, then \e import's scale and transform, and coincident
        vertices merged. Throws UnknownMeshName for a name of \e import not in the file, and
        MeshError for a missing or unreadable file, a file (or selection) without triangles, a
        non-finite vertex, or, for a solid, a surface that is not closed. */
    TriangleMesh readMeshFile(const std::string &path, const MeshImport &import = {});
}  // namespace needleplan

#endif
