#include "needleplan/search/ContinuousBound.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/FirstArcFamily.h"
#include "needleplan/geometry/Shapes.h"
#include "needleplan/search/RemainingDamageBound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>

namespace needleplan
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** Lowers every distance the bound uses by this much: Arc::distanceTo and the norms are
            rounded, the bound must not be. */
        constexpr double kRoundOff = 1e-12;

        /** A box of ports [x0, x1] x [y0, y1] and first-arc rotations [a0, a1], and its bound. */
        struct Cell
        {
            double x0, x1, y0, y1, a0, a1;
            double bound{0.0};
            std::size_t id{0};
        };

        /** The heap's order: the least bound first, ties to the older cell, so the run is fixed. */
        struct Later
        {
            bool operator()(const Cell &a, const Cell &b) const
            {
                return a.bound > b.bound || (a.bound == b.bound && a.id > b.id);
            }
        };

        /** Sagitta of a minor arc of radius r on a chord d <= 2r: how far it strays from the chord. */
        double sagitta(double r, double d)
        {
            return r - std::sqrt(std::max(0.0, r * r - 0.25 * d * d));
        }

        class CellBound
        {
        public:
            CellBound(double radius, const std::vector<Eigen::Vector3d> &targets, const Eigen::Vector3d &middle)
              : radius_(radius), targets_(targets), z_(middle.z())
            {
                // Per first target, a unit reference direction across the chord from the middle
                // of the rectangle: x, or y where x runs (nearly) along that chord.
                for (const Eigen::Vector3d &t : targets_)
                {
                    const Eigen::Vector3d u = (t - middle).normalized();
                    Eigen::Vector3d a = Eigen::Vector3d::UnitX() - u.x() * u;
                    if (a.norm() < 0.5)
                        a = Eigen::Vector3d::UnitY() - u.y() * u;
                    reference_.push_back(a.normalized());
                }
            }

            /** The least damage any chain from a (port, rotation) of \e cell can have, or at
                least \e cutoff (the caller drops the box then). */
            double operator()(const Cell &cell, double cutoff) const
            {
                double least = cutoff;
                for (std::size_t f = 0; f < targets_.size(); ++f)
                    least = std::min(least, firstTargetBound(cell, f, least));
                return least;
            }

        private:
            /** The bound for chains with targets_[f] first; anything at least \e enough is
                as good as \e enough to the caller, so the costly part is skipped there. */
            double firstTargetBound(const Cell &cell, std::size_t f, double enough) const
            {
                const double r = radius_;
                const Eigen::Vector3d &t = targets_[f];
                // The nearest and farthest port of the box from t: the first arc's length
                // 2 R asin(d / 2R) grows with the chord d, so the nearest port bounds it.
                const double dx = std::max({cell.x0 - t.x(), 0.0, t.x() - cell.x1});
                const double dy = std::max({cell.y0 - t.y(), 0.0, t.y() - cell.y1});
                const double dz = t.z() - z_;
                const double dMin = std::sqrt(dx * dx + dy * dy + dz * dz);
                if (dMin > 2.0 * r)
                    return kInfinity;  // no first arc of radius R reaches t from the box
                const double fx = std::max(std::abs(cell.x0 - t.x()), std::abs(cell.x1 - t.x()));
                const double fy = std::max(std::abs(cell.y0 - t.y()), std::abs(cell.y1 - t.y()));
                const double dMax = std::sqrt(fx * fx + fy * fy + dz * dz);
                const double first = 2.0 * r * std::asin(std::min(1.0, dMin / (2.0 * r))) - kRoundOff;
                std::vector<Eigen::Vector3d> remaining;
                for (std::size_t i = 0; i < targets_.size(); ++i)
                    if (i != f)
                        remaining.push_back(targets_[i]);
                if (remaining.empty())
                    return first;

                const Eigen::Vector3d p0(0.5 * (cell.x0 + cell.x1), 0.5 * (cell.y0 + cell.y1), z_);
                const double rho = 0.5 * std::hypot(cell.x1 - cell.x0, cell.y1 - cell.y0);
                const double delta = 0.5 * (cell.a1 - cell.a0);
                const double hMax = sagitta(r, std::min(dMax, 2.0 * r));
                const double d0 = (t - p0).norm();
                // Any first arc of the box lies within hMax of its chord, which lies within rho
                // of the middle port's chord: a bound for every rotation at once.
                const Segment chord{p0, t};
                std::vector<double> free(remaining.size());
                for (std::size_t i = 0; i < remaining.size(); ++i)
                    free[i] = chord.distanceTo(remaining[i]) - rho - hMax;
                // The rotation is measured from the reference direction fixed for t (not the
                // search's, which follows the second target): it turns little with the port, so
                // the arcs of a box stray little from its middle one.
                std::vector<double> toSet = free;
                std::optional<Arc> middle;
                Stray stray;
                if (d0 > 0.0 && d0 <= 2.0 * r)
                {
                    stray = strayOf(p0, rho, delta, d0, dMax, hMax, t, reference_[f]);
                    middle = FirstArcFamily(p0, t, r, p0 + reference_[f]).arcAt(0.5 * (cell.a0 + cell.a1));
                    // A first arc must leave the port into the tissue (heading z > 0): where none
                    // of the box's can, the box has no chain to t first.
                    if (middle->e2.z() + stray.heading <= 0.0)
                        return kInfinity;
                    for (std::size_t i = 0; i < remaining.size(); ++i)
                        toSet[i] = std::max(toSet[i], middle->distanceTo(remaining[i]) - stray.point);
                }
                for (double &d : toSet)
                    d = std::max(0.0, d - kRoundOff);
                const double rest = remainingDamageBoundFromDistances(toSet, remaining);
                if (!(first + rest < enough))
                    return first + rest;
                // The order's second target is reached by one arc from the first: the least
                // over the second targets of its bound, with the rest's.
                double second = enough - first;
                for (std::size_t s = 0; s < targets_.size() && middle; ++s)
                    if (s != f)
                        second = std::min(second, secondArcBound(*middle, stray, f, s, toSet, second));
                return first + std::max(rest, middle ? second - kRoundOff : 0.0);
            }

            /** How far any first arc of the box strays from the box's middle arc, point by point
                at the same fraction of the chord: in position, and in heading (a bound on the
                distance between the unit headings). */
            struct Stray
            {
                double point{0.0};
                double heading{2.0};
            };

            /** A bound on the damage after the first arc when the order's second target is
                targets_[s]. Its arc leaves some point P of the first arc along the heading e there,
                so its length is 2 R beta with beta the angle between e and s - P, and |s - P| =
                2 R sin beta: at least 2 R max(beta, asin(|s - P| / 2R)). It is a minor arc, so it
                lies within the sagitta of its chord [P, s]; the arcs after it start on the first
                arc or on it, so the Steiner-type bound of the rest takes each target's distance to
                the first arc (\e toFirst, in the order of the targets but f) or to that chord
                band. The least over pieces of the middle arc, each widened by its own extent and
                the stray, of the second arc's bound plus the rest's; or \e enough if that is less
                (the pieces that cannot go below it are skipped). */
            double secondArcBound(const Arc &middle, const Stray &stray, std::size_t f, std::size_t s,
                                  const std::vector<double> &toFirst, double enough) const
            {
                constexpr int kPieces = 16;
                const double r = radius_;
                const Eigen::Vector3d &target = targets_[s];
                const double half = 0.5 * middle.angle / kPieces;  // a piece's half-width in angle
                const double headingStray = 2.0 * std::asin(std::min(1.0, 0.5 * stray.heading)) + half;
                const double moved = stray.point + r * half;  // a point of a piece moves at most this far
                std::vector<Eigen::Vector3d> rest;
                std::vector<double> toFirstOfRest;
                for (std::size_t i = 0, k = 0; i < targets_.size(); ++i)
                {
                    if (i == f)
                        continue;
                    if (i != s)
                    {
                        rest.push_back(targets_[i]);
                        toFirstOfRest.push_back(toFirst[k]);
                    }
                    ++k;
                }
                std::vector<double> toSet(rest.size());
                double least = enough;
                for (int j = 0; j < kPieces; ++j)
                {
                    const double at = (2 * j + 1) * half;
                    const Eigen::Vector3d from = middle.pointAt(at);
                    const Eigen::Vector3d towards = target - from;
                    const Eigen::Vector3d heading = middle.headingAt(at);
                    const double chord = towards.norm();
                    const double beta = std::atan2(heading.cross(towards).norm(), heading.dot(towards));
                    const double turned = headingStray + (moved < chord ? std::asin(moved / chord) : kPi);
                    const double chordLow = std::max(0.0, chord - moved);
                    const double angle = std::max(beta - turned, std::asin(std::min(1.0, chordLow / (2.0 * r))));
                    const double length = std::max(0.0, 2.0 * r * angle);
                    if (!(length < least))
                        continue;  // the rest only adds
                    const double bulge = sagitta(r, std::min(2.0 * r, chord + moved));
                    const Segment second{from, target};
                    for (std::size_t k = 0; k < rest.size(); ++k)
                        toSet[k] = std::max(0.0, std::min(toFirstOfRest[k],
                                                          second.distanceTo(rest[k]) - moved - bulge - kRoundOff));
                    least = std::min(least, length + remainingDamageBoundFromDistances(toSet, rest));
                }
                return least;
            }

            /** The stray of strayOf: in position rho + |g - g0| + h0 |w - w0|, in heading the
                change of e(x) = (sqrt(R^2 - x^2) u + x w) / R (docs/algorithms.md, "The
                certificate"). */
            Stray strayOf(const Eigen::Vector3d &p0, double rho, double delta, double d0, double dMax,
                           double hMax, const Eigen::Vector3d &t, const Eigen::Vector3d &a) const
            {
                const double r = radius_;
                // The bulge g(lambda d) changes with the chord by at most (d/4)/sqrt(R^2 - d^2/4).
                const double slope = dMax < 2.0 * r ? 0.25 * dMax / std::sqrt(r * r - 0.25 * dMax * dMax) : kInfinity;
                const double dg = std::min(hMax, rho * slope);
                const Eigen::Vector3d u0 = (t - p0) / d0;
                const double du = std::min(2.0, 2.0 * rho / d0);
                // v = n / |n| with n = a - (a.u) u, so |n - n0| <= 2 |u - u0|.
                const Eigen::Vector3d n0 = a - a.dot(u0) * u0;
                const double dn = 2.0 * du;
                // FirstArcFamily falls back to another reference direction near the chord's line:
                // only where n keeps clear of 0 over the box is the reference continuous.
                const bool clear = n0.norm() - dn > 1e-9 * std::max(1.0, r);
                const double dv = clear ? std::min(2.0, 2.0 * dn / n0.norm()) : 2.0;
                const double dw = std::min(2.0, std::min(2.0, delta) + 2.0 * dv + du);
                Stray stray;
                stray.point = rho + dg + sagitta(r, d0) * dw;
                // x = lambda d moves by at most rho / 2; sqrt(R^2 - x^2) by at most that times
                // x / sqrt(R^2 - x^2) <= (dMax / 2) / sqrt(R^2 - dMax^2 / 4).
                const double dx = 0.5 * rho;
                const double dRoot =
                    dMax < 2.0 * r ? std::min(r, dx * 0.5 * dMax / std::sqrt(r * r - 0.25 * dMax * dMax)) : r;
                stray.heading = std::min(2.0, (dRoot + r * du + dx + 0.5 * d0 * dw) / r);
                return stray;
            }

            double radius_;
            const std::vector<Eigen::Vector3d> &targets_;
            double z_;
            std::vector<Eigen::Vector3d> reference_;
        };
    }  // namespace

    ContinuousBound continuousLowerBound(double radius, const std::vector<Eigen::Vector3d> &targets,
                                         const PortGrid &ports, double incumbent,
                                         const ContinuousBoundSettings &settings)
    {
        if (!(radius > 0.0) || targets.empty())
            throw std::invalid_argument("continuousLowerBound: a radius > 0 and at least one target are needed");
        const Eigen::Vector3d middle(0.5 * (ports.xMin + ports.xMax), 0.5 * (ports.yMin + ports.yMax), ports.z);
        const CellBound boundOf(radius, targets, middle);
        // Which side to halve: the one along which the box's arcs stray most, a rotation
        // weighed by how far a typical first arc bulges from its chord.
        double bulge = 0.0;
        for (const Eigen::Vector3d &t : targets)
            bulge = std::max(bulge, sagitta(radius, std::min((t - middle).norm(), 2.0 * radius)));
        ContinuousBound result;
        // Boxes whose bound comes within the tolerance of the incumbent are dropped; the least of
        // their bounds stays part of the answer.
        const double cutoff =
            std::isfinite(incumbent) ? incumbent - settings.relativeGap * std::abs(incumbent) : incumbent;
        double dropped = incumbent;
        std::priority_queue<Cell, std::vector<Cell>, Later> open;
        auto keep = [&](const Cell &cell) {
            if (cell.bound < cutoff)
                open.push(cell);
            else
                dropped = std::min(dropped, cell.bound);
        };
        Cell whole{ports.xMin, ports.xMax, ports.yMin, ports.yMax, -kPi, kPi};
        whole.bound = boundOf(whole, cutoff);
        whole.id = result.cells++;
        keep(whole);
        while (!open.empty() && result.cells + 2 <= settings.maxCells)
        {
            const Cell cell = open.top();
            open.pop();
            const double wx = cell.x1 - cell.x0, wy = cell.y1 - cell.y0, wa = bulge * (cell.a1 - cell.a0);
            Cell low = cell, high = cell;
            if (wx >= wy && wx >= wa)
                low.x1 = high.x0 = 0.5 * (cell.x0 + cell.x1);
            else if (wy >= wa)
                low.y1 = high.y0 = 0.5 * (cell.y0 + cell.y1);
            else
                low.a1 = high.a0 = 0.5 * (cell.a0 + cell.a1);
            for (Cell *child : {&low, &high})
            {
                // A child is inside its parent: its bound is at least the parent's.
                child->bound = std::max(cell.bound, boundOf(*child, cutoff));
                child->id = result.cells++;
                keep(*child);
            }
        }
        // Every box left open has a bound at least the top's.
        result.closed = open.empty();
        result.lowerBound = std::min(dropped, open.empty() ? incumbent : open.top().bound);
        return result;
    }
}  // namespace needleplan
