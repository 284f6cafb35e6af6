#include "ChainCostBound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace needleplan::detail
{
    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();
        /** The longest chain bounded (deeper orders get no floor). */
        constexpr std::size_t kMaxTargets = 16;
        /** Relative round-off of the closed form's products and square roots. */
        constexpr double kRoundOff = 1e-16;
        /** Every error estimate below is taken this many times over. */
        constexpr double kSafety = 1e3;
        /** The enumeration keeps a root up to 1e-12 (radians) past either end of its arc. */
        constexpr double kLeastMargin = 1e-9;
        /** A frame worse than this (relative) is not grown further: its chains are bounded by
            their cost so far (the error estimates are first order, good far beyond it). */
        constexpr double kWorstFrameError = 1e-5;
        /** A chain's arcs miss their targets by up to 1e-10 R (limit::kTurningPointResidual),
            which shortens an arc of chord D by less than this fraction of it. */
        constexpr double kResidualShave = 1e-9;
        /** The enumeration moves a root by up to 1e-12 (radians) onto its arc's ends, which
            moves D^2 = K - 2 R rho cos u by up to this fraction of K (2 R rho <= K). */
        constexpr double kEndClampShave = 1e-12;
        /** 1/6 (a product is cheaper than a division; the shave above dwarfs its rounding). */
        constexpr double kSixth = 1.0 / 6.0;
    }  // namespace

    struct ChainCostBound::RoughArc
    {
        Eigen::Vector3d center, e1, e2;
        double endCos, endSin;  // of its angle (at most pi)
        double error;           // of the frame, relative to the lengths involved
        double endError;        // of the end's direction
    };

    struct ChainCostBound::ClosedForm
    {
        double x, y, rho, a0, b0, k;
        double error;  // of A0 and B0
        double chordSine;   // floor on sin(theta / 2) of the arc from either root to the target
        bool mayHaveRoots;  // false: surely none
    };

    struct ChainCostBound::Roots
    {
        int count{0};  // -1: some, where is not known well enough
        std::array<double, 2> cosS{}, sinS{};
        double directionError{0.0};  // of cosS and sinS
    };

    ChainCostBound::ChainCostBound(double radius, const std::vector<Eigen::Vector3d> &targets, bool treeOfArcs)
      : radius_(radius), halfInverseRadius_(0.5 / radius), targets_(targets), treeOfArcs_(treeOfArcs)
    {
    }

    ChainCostFloor ChainCostBound::floorFrom(const Arc &first, double endCos, double endSin,
                                             const std::vector<int> &order, const ChainCostFloor &cutoff) const
    {
        ChainCostFloor floor{kInfinity, kInfinity};
        if (order.size() > kMaxTargets)
            return {0.0, 0.0};
        // Each depth's arcs to start on follow the depth before's: (n + 1) n / 2 at most.
        std::array<RoughArc, kMaxTargets * (kMaxTargets + 1) / 2> reach;
        RoughArc &arc = reach[0];
        arc.center = first.center;
        arc.e1 = first.e1;
        arc.e2 = first.e2;
        const bool halfCircle = !(endSin >= 0.0);  // then a half circle holds it
        arc.endCos = halfCircle ? -1.0 : endCos;
        arc.endSin = halfCircle ? 0.0 : endSin;
        arc.error = kRoundOff;
        arc.endError = kRoundOff;
        descend(reach.data(), 1, order, 1, first.length(), true, cutoff, floor);
        return floor;
    }

    void ChainCostBound::descend(RoughArc *reach, std::size_t reachCount, const std::vector<int> &order,
                                 std::size_t depth, double cost, bool pattern, const ChainCostFloor &cutoff,
                                 ChainCostFloor &floor) const
    {
        const Eigen::Vector3d &target = targets_[std::size_t(order[depth])];
        const bool lastTarget = depth + 1 == order.size();
        auto offer = [&floor](double chainCost, bool inPattern) {
            floor.any = std::min(floor.any, chainCost);
            if (inPattern)
                floor.pattern = std::min(floor.pattern, chainCost);
        };
        // Only a floor below the cut-offs (and below this floor so far) matters: any other
        // branch is bounded by what it costs at least.
        auto matters = [&](double atLeast, bool inPattern) {
            return atLeast < std::min(cutoff.any, floor.any) ||
                   (inPattern && atLeast < std::min(cutoff.pattern, floor.pattern));
        };
        const std::size_t starts = treeOfArcs_ ? reachCount : 1;
        RoughArc *next = reach + reachCount;
        for (std::size_t j = 0; j < starts; ++j)
        {
            const bool inPattern = pattern && j == 0;
            const ClosedForm form = closedFormOn(reach[j], target);
            if (!form.mayHaveRoots)
                continue;
            // asin(x) >= x (1 + x^2 / 6): a cheaper floor first.
            const double x = form.chordSine;
            double reached = cost + 2.0 * radius_ * x * (1.0 + x * x * kSixth);
            if (matters(reached, inPattern))
                reached = cost + 2.0 * radius_ * std::asin(x);
            if (!matters(reached, inPattern))
            {
                offer(reached, inPattern);
                continue;
            }
            const Roots roots = rootsOn(reach[j], form);
            if (roots.count == 0)
                continue;
            if (lastTarget || roots.count < 0)
            {
                offer(reached, inPattern);  // where the roots are not known, nor is what follows
                continue;
            }
            for (int i = 0; i < roots.count; ++i)
            {
                const double cosS = roots.cosS[std::size_t(i)], sinS = roots.sinS[std::size_t(i)];
                bool backward = false;
                if (!childFrom(reach[j], cosS, sinS, roots.directionError, target, next[0], backward))
                {
                    if (!backward)
                        offer(reached, inPattern);
                    continue;
                }
                std::size_t nextCount = 1;
                if (treeOfArcs_)
                {
                    // The arc it leaves, cut where it leaves, and those that one grew from.
                    next[1] = reach[j];
                    next[1].endCos = cosS;
                    next[1].endSin = sinS;
                    next[1].endError = roots.directionError;
                    std::copy(reach + j + 1, reach + reachCount, next + 2);
                    nextCount = reachCount - j + 1;
                }
                descend(next, nextCount, order, depth + 1, reached, inPattern, cutoff, floor);
            }
        }
    }

    ChainCostBound::ClosedForm ChainCostBound::closedFormOn(const RoughArc &arc, const Eigen::Vector3d &target) const
    {
        // The closed form of TurningPoint.cpp's candidates(): A0 - B0 cos u = 0 with u = s - psi.
        ClosedForm form{};
        const double r = radius_;
        const Eigen::Vector3d rel = target - arc.center;
        form.x = rel.dot(arc.e1);
        form.y = rel.dot(arc.e2);
        const double rho2 = form.x * form.x + form.y * form.y;
        const double k = rel.squaredNorm() + r * r;
        form.a0 = k * (k - 4.0 * r * r) + 4.0 * r * r * rho2;
        // x, y and |T - C| are off by about (error + round-off) sqrt(K); A0 and B0 by that on
        // terms of K^2.
        form.k = k;
        form.error = 16.0 * (arc.error + kRoundOff) * k * k;
        // |A0| > |B0| + margin, squared: no square root where there is no root.
        const double excess = std::abs(form.a0) - kSafety * form.error;
        const double b0Squared = 16.0 * r * r * rho2 * (k - 2.0 * r * r) * (k - 2.0 * r * r);
        form.mayHaveRoots = !(excess > 0.0 && excess * excess > b0Squared * (1.0 + 1e-12));
        if (!form.mayHaveRoots)
            return form;
        form.rho = std::sqrt(rho2);
        form.b0 = 4.0 * r * form.rho * (k - 2.0 * r * r);
        // D^2 = K - 2 R rho cos u = K - A0 / (2 (K - 2R^2)), shaved by its error.
        const double inverse = 1.0 / (2.0 * (k - 2.0 * r * r));
        const double chordError = form.error * std::abs(inverse) + 4.0 * (arc.error + kRoundOff) * k;
        const double chord2 =
            std::isfinite(inverse) ? k - form.a0 * inverse - kSafety * chordError - kEndClampShave * k : 0.0;
        const double sine = std::sqrt(std::max(0.0, chord2)) * halfInverseRadius_ * (1.0 - kResidualShave);
        form.chordSine = std::min(1.0, sine);
        return form;
    }

    ChainCostBound::Roots ChainCostBound::rootsOn(const RoughArc &arc, const ClosedForm &form) const
    {
        Roots roots;
        roots.count = -1;
        if (!(std::abs(form.b0) > 0.0) || !(form.rho > 0.0))
            return roots;
        const double c = std::clamp(form.a0 / form.b0, -1.0, 1.0);
        const double sd = std::sqrt(std::max(0.0, 1.0 - c * c));
        // cos u is off by about cosineError, the roots' directions by that over sin(delta).
        const double cosineError = form.error * 2.0 / std::abs(form.b0);
        // ... and by the coordinates' error over rho, through the direction psi of (x, y).
        const double coordinateError = 2.0 * (arc.error + kRoundOff) * std::sqrt(form.k);
        roots.directionError = (cosineError + kRoundOff) / sd + coordinateError / form.rho + 4.0 * arc.error;
        const double margin = kLeastMargin + kSafety * (roots.directionError + arc.endError);
        if (!(margin < 0.1))
            return roots;  // the directions are not good enough to tell which root is on the arc
        const double x = form.x / form.rho, y = form.y / form.rho;
        const std::array<double, 2> cosS{x * c + y * sd, x * c - y * sd};
        const std::array<double, 2> sinS{y * c - x * sd, y * c + x * sd};
        roots.count = 0;
        for (std::size_t i = 0; i < 2; ++i)
        {
            if (sinS[i] < -margin || arc.endCos * sinS[i] - arc.endSin * cosS[i] > margin)
                continue;
            roots.cosS[std::size_t(roots.count)] = cosS[i];
            roots.sinS[std::size_t(roots.count)] = sinS[i];
            ++roots.count;
        }
        return roots;
    }

    bool ChainCostBound::childFrom(const RoughArc &arc, double cosS, double sinS, double directionError,
                                   const Eigen::Vector3d &target, RoughArc &child, bool &backward) const
    {
        // turningPointAt()'s new arc, from the root's direction.
        const double r = radius_;
        const Eigen::Vector3d point = arc.center + r * (arc.e1 * cosS + arc.e2 * sinS);
        const Eigen::Vector3d heading = -arc.e1 * sinS + arc.e2 * cosS;
        const Eigen::Vector3d d = target - point;
        const double a = d.dot(heading);
        const Eigen::Vector3d across = d - a * heading;
        const double b = across.norm();
        const double scale = d.norm() + r;
        // The point and heading are off by about pointError (of scale), the new frame by some
        // times that over the target's distance from the heading line (across / b, and the
        // centre R across / b from the point).
        const double pointError = 4.0 * (directionError + arc.error + kRoundOff);
        if (a < -kSafety * pointError * scale)
        {
            backward = true;  // a new arc of pi or more: the enumeration takes none
            return false;
        }
        if (!(b > 0.0))
            return false;
        child.error = 8.0 * pointError * scale / b;
        if (!(child.error < kWorstFrameError))
            return false;
        const Eigen::Vector3d m = across / b;
        child.center = point + r * m;
        child.e1 = -m;
        child.e2 = heading;
        const double h = std::sqrt(a * a + (r - b) * (r - b));
        // An arc about pi long lies in the half circle.
        child.endCos = a > 0.0 ? (r - b) / h : -1.0;
        child.endSin = a > 0.0 ? a / h : 0.0;
        child.endError = child.error;
        return true;
    }
}  // namespace needleplan::detail
