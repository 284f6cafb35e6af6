#include "needleplan/validity/ObstacleEnvironment.h"

#include "MeshInside.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Geometry>
#include <limits>
#include <mutex>

namespace needleplan
{
    namespace
    {
        using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

        fcl::Transform3d translation(const Eigen::Vector3d &t)
        {
            fcl::Transform3d transform = fcl::Transform3d::Identity();
            transform.translation() = t;
            return transform;
        }

        /** The mesh as an FCL bounding-volume tree of \e BV boxes. */
        template <typename BV>
        Geometry meshGeometry(const TriangleMesh &mesh)
        {
            auto model = std::make_shared<fcl::BVHModel<BV>>();
            std::vector<fcl::Triangle> triangles;
            for (const Eigen::Vector3i &t : mesh.triangles)
                triangles.emplace_back(std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2]));
            model->beginModel();
            model->addSubModel(mesh.vertices, triangles);
            model->endModel();
            return model;
        }

        /** The capsule around a - b as an FCL object (a sphere when a = b). */
        fcl::CollisionObjectd capsuleObject(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double radius)
        {
            const Eigen::Vector3d axis = b - a;
            const double length = axis.norm();
            if (length == 0.0)
                return fcl::CollisionObjectd(std::make_shared<fcl::Sphered>(radius), translation(a));
            fcl::Transform3d pose = translation(0.5 * (a + b));
            pose.linear() =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
            return fcl::CollisionObjectd(std::make_shared<fcl::Capsuled>(radius, length), pose);
        }

        bool overlaps(const AlignedBox &a, const AlignedBox &b)
        {
            return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
        }
    }  // namespace

    /** The obstacles as FCL objects in a broad-phase tree. */
    struct FclScene
    {
        std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
        fcl::DynamicAABBTreeCollisionManagerd manager;

        void add(Geometry geometry, const fcl::Transform3d &pose)
        {
            objects.push_back(std::make_unique<fcl::CollisionObjectd>(std::move(geometry), pose));
            objects.back()->computeAABB();
        }

        void setup()
        {
            std::vector<fcl::CollisionObjectd *> raw;
            for (const auto &object : objects)
                raw.push_back(object.get());
            manager.registerObjects(raw);
            manager.setup();
        }
    };

    struct ObstacleEnvironment::Impl
    {
        /** For collisions: the meshes in OBB trees, for which FCL bounds a capsule in closed form
            (it fits an OBBRSS to the capsule's bounding vertices, an eigen-decomposition per query,
            10 % of the prostate example's time). OBBRSS tests overlaps by its OBB alone: the
            same boxes, the same answers. */
        FclScene collision;
        /** For distances, which FCL has for OBBRSS trees but not for OBB ones: built on the
            first distance query (the search asks none). */
        mutable FclScene distance;
        mutable std::once_flag distanceBuilt;
        std::vector<AlignedBox> bounds;
        std::vector<TriangleMesh> allMeshes;      // every mesh, for the distance scene
        std::vector<detail::MeshInside> insides;  // the closed ones'
        std::vector<Sphere> spheres;
        std::vector<AlignedBox> boxes;

        /** Adds the spheres and boxes to \e scene, then the meshes in \e BV trees. */
        template <typename BV>
        void fill(FclScene &scene) const
        {
            for (const Sphere &s : spheres)
                scene.add(std::make_shared<fcl::Sphered>(s.radius), translation(s.center));
            for (const AlignedBox &b : boxes)
                scene.add(std::make_shared<fcl::Boxd>(b.max - b.min), translation(0.5 * (b.min + b.max)));
            for (const TriangleMesh &m : allMeshes)
                scene.add(meshGeometry<BV>(m), fcl::Transform3d::Identity());
            scene.setup();
        }

        fcl::DynamicAABBTreeCollisionManagerd &distanceManager() const
        {
            std::call_once(distanceBuilt, [this] { fill<fcl::OBBRSSd>(distance); });
            return distance.manager;
        }
    };

    ObstacleEnvironment::ObstacleEnvironment(std::vector<Sphere> spheres, std::vector<AlignedBox> boxes,
                                             std::vector<TriangleMesh> meshes, std::vector<MeshSurface> surfaces)
      : impl_(std::make_unique<Impl>())
    {
        for (const Sphere &s : spheres)
            impl_->bounds.push_back({s.center.array() - s.radius, s.center.array() + s.radius});
        for (const AlignedBox &b : boxes)
            impl_->bounds.push_back(b);
        for (const TriangleMesh &m : meshes)
            impl_->bounds.push_back(m.bounds());
        impl_->spheres = std::move(spheres);
        impl_->boxes = std::move(boxes);
        impl_->allMeshes = std::move(meshes);
        impl_->fill<fcl::OBBd>(impl_->collision);
        // A shell has no inside: only its triangles, in the tree, block.
        const std::size_t firstMesh = impl_->spheres.size() + impl_->boxes.size();
        impl_->insides.reserve(impl_->allMeshes.size());
        for (std::size_t m = 0; m < impl_->allMeshes.size(); ++m)
            if (m >= surfaces.size() || surfaces[m] == MeshSurface::Solid)
                impl_->insides.emplace_back(impl_->allMeshes[m], *impl_->collision.objects[firstMesh + m]);
    }

    ObstacleEnvironment::~ObstacleEnvironment() = default;

    std::size_t ObstacleEnvironment::size() const
    {
        return impl_->bounds.size();
    }

    bool ObstacleEnvironment::mayTouch(const AlignedBox &box) const
    {
        for (const AlignedBox &b : impl_->bounds)
            if (overlaps(b, box))
                return true;
        return false;
    }

    bool ObstacleEnvironment::collidesWithCapsule(const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                                  double radius) const
    {
        fcl::CollisionObjectd capsule = capsuleObject(a, b, radius);
        fcl::DefaultCollisionData<double> data;
        impl_->collision.manager.collide(&capsule, &data, fcl::DefaultCollisionFunction<double>);
        return data.result.isCollision();
    }

    double ObstacleEnvironment::distanceToCapsule(const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                                  double radius) const
    {
        if (impl_->bounds.empty())
            return std::numeric_limits<double>::infinity();
        if (collidesWithCapsule(a, b, radius) || contains(a))
            return 0.0;
        fcl::CollisionObjectd capsule = capsuleObject(a, b, radius);
        fcl::DefaultDistanceData<double> data;
        impl_->distanceManager().distance(&capsule, &data, fcl::DefaultDistanceFunction<double>);
        return std::max(0.0, data.result.min_distance);
    }

    bool ObstacleEnvironment::contains(const Eigen::Vector3d &p) const
    {
        for (const Sphere &s : impl_->spheres)
            if ((p - s.center).norm() <= s.radius)
                return true;
        for (const AlignedBox &b : impl_->boxes)
            if (b.contains(p))
                return true;
        for (const detail::MeshInside &inside : impl_->insides)
            if (inside.contains(p))
                return true;
        return false;
    }
}  // namespace needleplan
