#ifndef NEEDLEPLAN_VALIDITY_SRC_MESH_INSIDE_H
#define NEEDLEPLAN_VALIDITY_SRC_MESH_INSIDE_H

// Internal to the validity layer: the inside of a closed mesh, remembered by cells. Not installed.

#include "needleplan/geometry/Shapes.h"
#include "needleplan/geometry/TriangleMesh.h"

#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace needleplan::detail
{
    /** Whether points lie inside one closed mesh: TriangleMesh::contains(), a winding number
        over every triangle, remembered for the cells of a grid over the mesh's bounding box that
        its surface does not reach. A point's winding number changes only where a path from it
        crosses the surface, so every point of a ball clear of the surface has the centre's; a
        cell whose ball FCL finds clear of the triangles takes its centre's answer, and a cell
        the surface may reach asks the winding number of each point. The same answers as
        TriangleMesh::contains(), at one winding number per cell met. Cells are filled as they
        are met, from any thread: each is a pure function of the mesh. */
    class MeshInside
    {
    public:
        /** \e mesh's inside, with \e surface its triangles in FCL; both must outlive this. */
        MeshInside(const TriangleMesh &mesh, const fcl::CollisionObjectd &surface);

        /** TriangleMesh::contains(p). */
        bool contains(const Eigen::Vector3d &p) const;

    private:
        enum State : std::uint8_t
        {
            kUnknown,
            kOutside,
            kInside,
            kNearSurface
        };
        std::size_t cellOf(const Eigen::Vector3d &p) const;
        State classify(std::size_t cell) const;

        const TriangleMesh &mesh_;
        const fcl::CollisionObjectd &surface_;
        AlignedBox box_;
        Eigen::Vector3d cellSize_;
        std::array<std::size_t, 3> counts_{};
        double ballRadius_{0.0};
        std::unique_ptr<std::atomic<std::uint8_t>[]> states_;
    };
}  // namespace needleplan::detail

#endif
