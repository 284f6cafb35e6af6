#include "needleplan/plan/TubeMesh.h"

#include "needleplan/geometry/Angles.h"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        /** Consecutive points closer than this many radii are one point: a segment that short has
            no reliable direction, and the tube cannot show it. */
        constexpr double kMergeRadii = 1e-9;

        /** The centreline without repeated points, checked. */
        std::vector<Eigen::Vector3d> distinctPoints(const std::vector<Eigen::Vector3d> &centreline, double radius)
        {
            std::vector<Eigen::Vector3d> points;
            for (const Eigen::Vector3d &p : centreline)
            {
                if (!p.allFinite())
                    throw std::invalid_argument("tube mesh: a centreline point is not finite");
                if (points.empty() || (p - points.back()).norm() > kMergeRadii * radius)
                    points.push_back(p);
            }
            if (points.size() < 2)
                throw std::invalid_argument("tube mesh: the centreline needs at least 2 distinct points");
            return points;
        }

        /** The centreline cut at every bend sharper than 90 degrees, each piece keeping the
            bend's point: within a piece, consecutive segment directions have a dot product >= 0,
            so the mean of two is never shorter than sqrt(2) and the rings stay well-defined. */
        std::vector<std::vector<Eigen::Vector3d>> runs(const std::vector<Eigen::Vector3d> &points)
        {
            std::vector<std::vector<Eigen::Vector3d>> out{{points[0], points[1]}};
            for (std::size_t i = 2; i < points.size(); ++i)
            {
                const Eigen::Vector3d before = points[i - 1] - points[i - 2], after = points[i] - points[i - 1];
                if (before.dot(after) < 0)
                    out.push_back({points[i - 1]});
                out.back().push_back(points[i]);
            }
            return out;
        }

        /** The tube's direction at each point of a run: the segment's at the ends, the mean of
            the two segments' directions between. */
        std::vector<Eigen::Vector3d> ringDirections(const std::vector<Eigen::Vector3d> &run)
        {
            std::vector<Eigen::Vector3d> segment;
            for (std::size_t i = 1; i < run.size(); ++i)
                segment.push_back((run[i] - run[i - 1]).normalized());
            std::vector<Eigen::Vector3d> direction{segment.front()};
            for (std::size_t i = 1; i < segment.size(); ++i)
                direction.push_back((segment[i - 1] + segment[i]).normalized());
            direction.push_back(segment.back());
            return direction;
        }

        class TubeBuilder
        {
        public:
            TubeBuilder(double radius, std::size_t sides) : radius_(radius), sides_(sides)
            {
            }

            /** One capped tube along \e run, its rings' first vertex turned by \e phase steps. */
            void addRun(const std::vector<Eigen::Vector3d> &run, double phase)
            {
                const std::vector<Eigen::Vector3d> direction = ringDirections(run);
                // unitOrthogonal() picks the two largest coordinates, so it never divides by
                // one that can be zero.
                Eigen::Vector3d normal = direction[0].unitOrthogonal();
                const int first = int(mesh_.vertices.size());
                for (std::size_t i = 0; i < run.size(); ++i)
                {
                    if (i > 0)
                        normal = transported(normal, direction[i - 1], direction[i]);
                    addRing(run[i], direction[i], normal, phase);
                }
                addSides(first, run.size());
                addCap(first, run.front(), false);
                addCap(first + int((run.size() - 1) * sides_), run.back(), true);
            }

            TriangleMesh take()
            {
                return std::move(mesh_);
            }

        private:
            /** \e normal moved by the least rotation from direction \e from to \e to (parallel
                transport), then made exactly normal to \e to again against rounding drift. */
            static Eigen::Vector3d transported(const Eigen::Vector3d &normal, const Eigen::Vector3d &from,
                                               const Eigen::Vector3d &to)
            {
                const Eigen::Vector3d moved = Eigen::Quaterniond::FromTwoVectors(from, to) * normal;
                return (moved - moved.dot(to) * to).normalized();
            }

            void addRing(const Eigen::Vector3d &centre, const Eigen::Vector3d &direction,
                         const Eigen::Vector3d &normal, double phase)
            {
                const Eigen::Vector3d binormal = direction.cross(normal);
                for (std::size_t k = 0; k < sides_; ++k)
                {
                    const double angle = 2 * kPi * (double(k) + phase) / double(sides_);
                    mesh_.vertices.push_back(centre +
                                             radius_ * (std::cos(angle) * normal + std::sin(angle) * binormal));
                }
            }

            int vertex(int ring, std::size_t k) const
            {
                return ring + int(k % sides_);
            }

            /** Two triangles per quad between consecutive rings, counter-clockwise seen from
                outside (the angle grows from the normal towards direction x normal). */
            void addSides(int first, std::size_t rings)
            {
                for (std::size_t i = 0; i + 1 < rings; ++i)
                {
                    const int a = first + int(i * sides_), b = a + int(sides_);
                    for (std::size_t k = 0; k < sides_; ++k)
                    {
                        mesh_.triangles.emplace_back(vertex(a, k), vertex(a, k + 1), vertex(b, k + 1));
                        mesh_.triangles.emplace_back(vertex(a, k), vertex(b, k + 1), vertex(b, k));
                    }
                }
            }

            /** A fan from the end's centre point; \e last says which way it faces. */
            void addCap(int ring, const Eigen::Vector3d &centre, bool last)
            {
                mesh_.vertices.push_back(centre);
                const int c = int(mesh_.vertices.size()) - 1;
                for (std::size_t k = 0; k < sides_; ++k)
                {
                    if (last)
                        mesh_.triangles.emplace_back(c, vertex(ring, k), vertex(ring, k + 1));
                    else
                        mesh_.triangles.emplace_back(c, vertex(ring, k + 1), vertex(ring, k));
                }
            }

            double radius_;
            std::size_t sides_;
            TriangleMesh mesh_;
        };
    }  // namespace

    TriangleMesh tubeMesh(const std::vector<Eigen::Vector3d> &centreline, double radius, std::size_t sides)
    {
        if (!(std::isfinite(radius) && radius > 0))
            throw std::invalid_argument("tube mesh: the radius must be finite and > 0");
        if (sides < 3 || sides > 4096)
            throw std::invalid_argument("tube mesh: the number of sides must be from 3 to 4096");
        TubeBuilder builder(radius, sides);
        double phase = 0;
        for (const std::vector<Eigen::Vector3d> &run : runs(distinctPoints(centreline, radius)))
        {
            builder.addRun(run, phase);
            phase = 0.5 - phase;  // a folded-back piece shares its first point's ring plane
        }
        return builder.take();
    }
}  // namespace needleplan
