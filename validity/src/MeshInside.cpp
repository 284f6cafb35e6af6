#include "MeshInside.h"

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>

namespace needleplan::detail
{
    namespace
    {
        /** Cells along the box's longest side (at most this cubed in all: 256 KB a mesh). */
        constexpr double kCellsAlongLongest = 64.0;
        /** The cell's ball is grown by this fraction of its size and of the coordinates' size, so
            that a point the rounding of its cell's index puts a few ulps outside its cell is
            still in the ball. */
        constexpr double kBallMargin = 1e-9;
    }  // namespace

    MeshInside::MeshInside(const TriangleMesh &mesh, const fcl::CollisionObjectd &surface)
      : mesh_(mesh), surface_(surface), box_(mesh.bounds())
    {
        const Eigen::Vector3d extent = box_.max - box_.min;
        const double longest = extent.maxCoeff();
        const double side = longest > 0.0 ? longest / kCellsAlongLongest : 1.0;
        std::size_t total = 1;
        for (int axis = 0; axis < 3; ++axis)
        {
            counts_[std::size_t(axis)] =
                std::size_t(std::clamp(std::ceil(extent[axis] / side), 1.0, kCellsAlongLongest));
            cellSize_[axis] = extent[axis] > 0.0 ? extent[axis] / double(counts_[std::size_t(axis)]) : 0.0;
            total *= counts_[std::size_t(axis)];
        }
        const double scale = std::max(box_.min.cwiseAbs().maxCoeff(), box_.max.cwiseAbs().maxCoeff());
        const double halfDiagonal = 0.5 * cellSize_.norm();
        ballRadius_ = halfDiagonal + kBallMargin * (halfDiagonal + scale);
        states_ = std::make_unique<std::atomic<std::uint8_t>[]>(total);
        for (std::size_t k = 0; k < total; ++k)
            states_[k].store(kUnknown, std::memory_order_relaxed);
    }

    std::size_t MeshInside::cellOf(const Eigen::Vector3d &p) const
    {
        std::size_t index = 0;
        for (int axis = 2; axis >= 0; --axis)
        {
            const std::size_t count = counts_[std::size_t(axis)];
            const double at = cellSize_[axis] > 0.0 ? std::floor((p[axis] - box_.min[axis]) / cellSize_[axis]) : 0.0;
            index = index * count + std::size_t(std::clamp(at, 0.0, double(count - 1)));
        }
        return index;
    }

    MeshInside::State MeshInside::classify(std::size_t cell) const
    {
        Eigen::Vector3d centre;
        std::size_t rest = cell;
        for (int axis = 0; axis < 3; ++axis)
        {
            const std::size_t count = counts_[std::size_t(axis)];
            centre[axis] = box_.min[axis] + (double(rest % count) + 0.5) * cellSize_[axis];
            rest /= count;
        }
        fcl::Transform3d pose = fcl::Transform3d::Identity();
        pose.translation() = centre;
        const fcl::CollisionObjectd ball(std::make_shared<fcl::Sphered>(ballRadius_), pose);
        fcl::CollisionRequestd request;
        fcl::CollisionResultd result;
        fcl::collide(&ball, &surface_, request, result);
        if (result.isCollision())
            return kNearSurface;
        return mesh_.contains(centre) ? kInside : kOutside;
    }

    bool MeshInside::contains(const Eigen::Vector3d &p) const
    {
        if (!box_.contains(p))
            return false;
        std::atomic<std::uint8_t> &slot = states_[cellOf(p)];
        auto state = State(slot.load(std::memory_order_relaxed));
        if (state == kUnknown)
        {
            state = classify(std::size_t(&slot - states_.get()));
            slot.store(state, std::memory_order_relaxed);
        }
        return state == kNearSurface ? mesh_.contains(p) : state == kInside;
    }
}  // namespace needleplan::detail
