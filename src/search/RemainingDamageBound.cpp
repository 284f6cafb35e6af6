#include "needleplan/search/RemainingDamageBound.h"

#include "needleplan/geometry/LateralReach.h"

#include "../geometry/ArcDistance.h"

#include "needleplan/Limits.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        double reachFromSet(const std::vector<Arc> &arcs, const std::vector<Segment> &segments,
                            const Eigen::Vector3d &p, double radius)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const Arc &arc : arcs)
                nearest = std::min(nearest, leastPathLength(arc, p, radius));
            for (const Segment &segment : segments)
                nearest = std::min(nearest, leastPathLength(segment, p, radius));
            return nearest;
        }

        /** The points a bound runs over, with room for the distances it works with: on the
            stack for a search's targets, on the heap beyond. */
        class Terminals
        {
        public:
            explicit Terminals(std::size_t count)
              : count_(count)
            {
                if (count_ > limit::kMaxTargets)
                {
                    heapPoints_.resize(count_);
                    heapToSet_.resize(count_);
                    heapAttach_.resize(count_);
                    heapOutside_.resize(count_);
                }
            }
            std::size_t size() const
            {
                return count_;
            }
            const Eigen::Vector3d *&point(std::size_t i)
            {
                return count_ > limit::kMaxTargets ? heapPoints_[i] : points_[i];
            }
            /** The distance between terminals i and j: from the caller's table, or computed. */
            double distance(std::size_t i, std::size_t j)
            {
                if (distances_ != nullptr)
                    return distances_[indices_[i] * stride_ + indices_[j]];
                return (*point(i) - *point(j)).norm();
            }
            /** Terminal i is target \e index of a table of \e stride targets. */
            void setIndex(std::size_t i, std::size_t index, const double *distances, std::size_t stride)
            {
                indices_[i] = index;
                distances_ = distances;
                stride_ = stride;
            }
            double *toSet()
            {
                return count_ > limit::kMaxTargets ? heapToSet_.data() : toSet_.data();
            }
            double *attach()
            {
                return count_ > limit::kMaxTargets ? heapAttach_.data() : attach_.data();
            }
            /** Room for the spanning tree's list of terminals. */
            std::size_t *outside()
            {
                return count_ > limit::kMaxTargets ? heapOutside_.data() : outside_.data();
            }

        private:
            std::size_t count_;
            // Left uninitialised: every entry is written before it is read, and the bound is
            // computed for every chain a search ranks, where zeroing them showed in profiles.
            std::array<const Eigen::Vector3d *, limit::kMaxTargets> points_;
            std::array<double, limit::kMaxTargets> toSet_, attach_;
            std::array<std::size_t, limit::kMaxTargets> indices_;  // only with a table (<= kMaxTargets)
            std::array<std::size_t, limit::kMaxTargets> outside_;
            const double *distances_{nullptr};
            std::size_t stride_{0};
            std::vector<const Eigen::Vector3d *> heapPoints_;
            std::vector<double> heapToSet_, heapAttach_;
            std::vector<std::size_t> heapOutside_;
        };

        /** Prim's algorithm over the terminals and one more vertex, the reachable set, whose
            distance to terminal i is toSet()[i]. */
        double spanningTreeLength(Terminals &terminals)
        {
            // Start the tree at the set: each target's attachment cost is its distance to it.
            // The terminals not in the tree yet are kept packed in increasing order, so that each
            // pass looks at them alone and a tie still goes to the first; the edges are summed in
            // the order they join the tree, as ever (the bound is the same double).
            const std::size_t n = terminals.size();
            double *attach = terminals.attach();
            std::size_t *outside = terminals.outside();
            std::copy(terminals.toSet(), terminals.toSet() + n, attach);
            for (std::size_t i = 0; i < n; ++i)
                outside[i] = i;
            double length = 0.0;
            for (std::size_t left = n; left > 0; --left)
            {
                std::size_t nearest = 0;
                for (std::size_t k = 1; k < left; ++k)
                    if (attach[k] < attach[nearest])
                        nearest = k;
                length += attach[nearest];
                const std::size_t next = outside[nearest];
                for (std::size_t k = 0; k < nearest; ++k)
                    attach[k] = std::min(attach[k], terminals.distance(outside[k], next));
                for (std::size_t k = nearest; k + 1 < left; ++k)
                {
                    outside[k] = outside[k + 1];
                    attach[k] = std::min(attach[k + 1], terminals.distance(outside[k], next));
                }
            }
            return length;
        }

        /** The larger of the farthest attachment and half the spanning tree (see the header). */
        double steinerBound(Terminals &terminals)
        {
            const double farthest = *std::max_element(terminals.toSet(), terminals.toSet() + terminals.size());
            return std::max(farthest, 0.5 * spanningTreeLength(terminals));
        }

        /** The bound over \e terminals, each one's distance to the set given by \e toSet. */
        template <typename ToSet>
        double boundOver(Terminals &terminals, bool emptySet, ToSet toSet)
        {
            if (terminals.size() == 0)
                return 0.0;
            if (emptySet)
                return std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < terminals.size(); ++i)
                terminals.toSet()[i] = toSet(*terminals.point(i));
            return steinerBound(terminals);
        }

        Terminals terminalsOf(const std::vector<Eigen::Vector3d> &points)
        {
            Terminals terminals(points.size());
            for (std::size_t i = 0; i < points.size(); ++i)
                terminals.point(i) = &points[i];
            return terminals;
        }

        Terminals terminalsOf(const std::vector<Eigen::Vector3d> &targets, unsigned mask, const double *distances)
        {
            Terminals terminals(std::size_t(__builtin_popcount(mask)));
            std::size_t k = 0;
            for (std::size_t t = 0; t < targets.size(); ++t)
                if ((mask & (1u << t)) != 0)
                {
                    if (distances != nullptr && terminals.size() <= limit::kMaxTargets)
                        terminals.setIndex(k, t, distances, targets.size());
                    terminals.point(k++) = &targets[t];
                }
            return terminals;
        }

        /** The bound over \e terminals from their distances to the arcs and segments: each arc's
            own part (ArcDistance) computed once for all terminals. */
        double distanceBoundOver(Terminals &terminals, const std::vector<Arc> &arcs,
                                 const std::vector<Segment> &segments)
        {
            if (terminals.size() == 0)
                return 0.0;
            if (arcs.empty() && segments.empty())
                return std::numeric_limits<double>::infinity();
            double *toSet = terminals.toSet();
            std::fill(toSet, toSet + terminals.size(), std::numeric_limits<double>::infinity());
            for (const Arc &arc : arcs)
            {
                const detail::ArcDistance distance(arc);
                for (std::size_t i = 0; i < terminals.size(); ++i)
                    toSet[i] = std::min(toSet[i], distance(*terminals.point(i)));
            }
            for (const Segment &segment : segments)
                for (std::size_t i = 0; i < terminals.size(); ++i)
                    toSet[i] = std::min(toSet[i], segment.distanceTo(*terminals.point(i)));
            return steinerBound(terminals);
        }
    }  // namespace

    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Eigen::Vector3d> &remaining)
    {
        return remainingDamageBound(reachable, {}, remaining);
    }

    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                const std::vector<Eigen::Vector3d> &remaining)
    {
        Terminals terminals = terminalsOf(remaining);
        return distanceBoundOver(terminals, reachable, straight);
    }

    double remainingDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                const std::vector<Eigen::Vector3d> &targets, unsigned remaining,
                                const double *distances)
    {
        Terminals terminals = terminalsOf(targets, remaining, distances);
        return distanceBoundOver(terminals, reachable, straight);
    }

    void reachableSetDistances(const std::vector<Arc> &reachable, const std::vector<Eigen::Vector3d> &targets,
                               unsigned which, double *toSet)
    {
        // distanceBoundOver()'s distances, arc by arc in the same order: the same minima.
        for (std::size_t t = 0; t < targets.size(); ++t)
            if ((which & (1u << t)) != 0)
                toSet[t] = std::numeric_limits<double>::infinity();
        for (const Arc &arc : reachable)
        {
            const detail::ArcDistance distance(arc);
            for (std::size_t t = 0; t < targets.size(); ++t)
                if ((which & (1u << t)) != 0)
                    toSet[t] = std::min(toSet[t], distance(targets[t]));
        }
    }

    double remainingDamageBoundFromSetDistances(const double *toSet, const std::vector<Eigen::Vector3d> &targets,
                                                unsigned remaining, const double *distances)
    {
        Terminals terminals = terminalsOf(targets, remaining, distances);
        if (terminals.size() == 0)
            return 0.0;
        std::size_t k = 0;
        for (std::size_t t = 0; t < targets.size(); ++t)
            if ((remaining & (1u << t)) != 0)
                terminals.toSet()[k++] = toSet[t];
        return steinerBound(terminals);
    }

    double curvatureAwareDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                     const std::vector<Eigen::Vector3d> &remaining, double radius)
    {
        Terminals terminals = terminalsOf(remaining);
        return boundOver(terminals, reachable.empty() && straight.empty(),
                         [&](const Eigen::Vector3d &p) { return reachFromSet(reachable, straight, p, radius); });
    }

    double curvatureAwareDamageBound(const std::vector<Arc> &reachable, const std::vector<Segment> &straight,
                                     const std::vector<Eigen::Vector3d> &targets, unsigned remaining, double radius,
                                     const double *distances)
    {
        Terminals terminals = terminalsOf(targets, remaining, distances);
        return boundOver(terminals, reachable.empty() && straight.empty(),
                         [&](const Eigen::Vector3d &p) { return reachFromSet(reachable, straight, p, radius); });
    }

    double remainingDamageBoundFromDistances(const std::vector<double> &toSet,
                                             const std::vector<Eigen::Vector3d> &remaining)
    {
        if (toSet.size() != remaining.size())
            throw std::invalid_argument("remainingDamageBoundFromDistances: one distance per target is needed");
        Terminals terminals = terminalsOf(remaining);
        if (terminals.size() == 0)
            return 0.0;
        std::copy(toSet.begin(), toSet.begin() + std::ptrdiff_t(terminals.size()), terminals.toSet());
        return steinerBound(terminals);
    }
}  // namespace needleplan
