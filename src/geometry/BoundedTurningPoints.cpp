#include "needleplan/geometry/BoundedTurningPoints.h"

#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/TurningPoint.h"

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

namespace needleplan
{
    namespace
    {
        /** The scan step of the slope's sign on an arc, radians. */
        constexpr double kScanStep = kPi / 16.0;
        /** The most steps a straight piece's limit scan takes (each kScanStep R long, or longer). */
        constexpr double kMostStraightScanSteps = 64.0;
        /** Candidates closer than this (radians) are one. */
        constexpr double kSameParam = 1e-12;

        /** dL/ds from the frame (q, t, b) on a channel piece of curvature channelCurvature R
            (1 on an arc of radius R, 0 on a straight piece): the same planar closed form as
            shortestCsLength, without building the path; NaN inside the torus. */
        double slopeAt(const Eigen::Vector3d &q, const Eigen::Vector3d &t, const Eigen::Vector3d &b,
                       double channelCurvatureTimesR, const Eigen::Vector3d &target, double radius)
        {
            const Eigen::Vector3d d = target - q;
            const double along = d.dot(t);
            const Eigen::Vector3d perpendicular = d - along * t;
            const double across = perpendicular.norm();
            double cosPhi = 1.0;
            if (!planarCsSweepCosine(along, across, radius, cosPhi))
                return std::numeric_limits<double>::quiet_NaN();
            // On the heading line the CS path is straight (sweep 0): sigma does not matter.
            const double cosSigma = across > 0.0 ? perpendicular.dot(b) / across : 1.0;
            return -(cosPhi + channelCurvatureTimesR * cosSigma * (1.0 - cosPhi));
        }

        double slopeOnArc(const Arc &arc, double u, const Eigen::Vector3d &target)
        {
            const double c = std::cos(u), s = std::sin(u);
            const Eigen::Vector3d radial = arc.e1 * c + arc.e2 * s;
            return slopeAt(arc.center + arc.radius * radial, arc.e2 * c - arc.e1 * s, -radial, 1.0, target, arc.radius);
        }

        /** The arc's part [0, upTo]: the torus-boundary roots, and the local minima of L between. */
        void onArc(const Arc &whole, double upTo, const Eigen::Vector3d &target, std::vector<double> &out)
        {
            Arc arc = whole;
            arc.angle = upTo;
            // The roots split [0, upTo] into pieces each wholly outside or inside the torus.
            std::array<double, 4> breaks{0.0, upTo, upTo, upTo};
            std::size_t count = 1;
            for (const TurningPoint &tp : findTurningPoints(arc, target))
            {
                out.push_back(tp.s);
                breaks[count++] = tp.s;
            }
            breaks[count++] = upTo;
            auto slope = [&](double u) { return slopeOnArc(arc, u, target); };
            for (std::size_t k = 0; k + 1 < count; ++k)
            {
                const double a = breaks[k], b = breaks[k + 1];
                if (!(b - a > kSameParam))
                    continue;
                const unsigned n = unsigned(std::max(2.0, std::ceil((b - a) / kScanStep)));
                const double first = slope(a + (b - a) / double(n));  // strictly inside the piece
                if (std::isnan(first))
                    continue;  // inside the torus
                double uPrev = a, fPrev = slope(a);
                if (fPrev > 0.0)
                    out.push_back(a);  // L grows from the piece's start
                for (unsigned i = 1; i <= n; ++i)
                {
                    const double u = i == n ? b : a + (b - a) * double(i) / double(n);
                    const double f = i == 1 ? first : slope(u);
                    if (fPrev < 0.0 && f > 0.0)
                    {
                        // dL/ds goes from - to +: a local minimum in between.
                        boost::uintmax_t iterations = 60;
                        const auto root = boost::math::tools::toms748_solve(
                            slope, uPrev, u, fPrev, f, boost::math::tools::eps_tolerance<double>(48), iterations);
                        out.push_back(0.5 * (root.first + root.second));
                    }
                    uPrev = u;
                    fPrev = f;
                }
                if (fPrev < 0.0)
                    out.push_back(b);  // L still falls at the piece's end
            }
        }

        /** The straight segment from \e start (heading t), lengths [0, to]: closed form. In the
            plane of t and the target, from the point s along it the target is at (x - s, y);
            it is reachable outside |x - s| < w = sqrt(y (2R - y)) (for y < 2R). On each
            reachable interval dL/ds = -cos phi and the sweep phi moves one way: it grows from 0
            towards the torus ahead of it (minimum where phi = pi/2: x - s = R, if y >= R, else
            at the torus), and behind the torus it falls from the boundary's sweep in (pi, 2 pi)
            towards pi (minimum where phi = 3 pi/2: x - s = -R, if y < R, else at the torus). */
        void onStraight(const TipFrame &start, double to, double radius, const Eigen::Vector3d &target,
                        std::vector<double> &lengths)
        {
            const Eigen::Vector3d d = target - start.position();
            const double x = d.dot(start.heading());
            const double y = (d - x * start.heading()).norm();
            auto clamped = [to](double s) { return std::clamp(s, 0.0, to); };
            if (y >= 2.0 * radius)
            {
                lengths.push_back(clamped(x - radius));
                return;
            }
            const double w = std::sqrt(y * (2.0 * radius - y));
            if (x - w >= 0.0)  // the interval before the torus meets the segment
                lengths.push_back(std::clamp(y >= radius ? x - radius : x - w, 0.0, std::min(to, x - w)));
            if (x - w >= 0.0 && x - w <= to)
                lengths.push_back(x - w);  // the boundary: a single arc of radius R
            if (x + w <= to)  // the interval behind the torus
            {
                const double from = std::max(0.0, x + w);
                lengths.push_back(std::clamp(y < radius ? x + radius : x + w, from, to));
                if (x + w >= 0.0)
                    lengths.push_back(x + w);  // the boundary: a single arc of radius R
            }
        }

        /** Increasing, candidates closer than kSameParam taken once. */
        void sortOnce(std::vector<double> &params)
        {
            std::sort(params.begin(), params.end());
            params.erase(
                std::unique(params.begin(), params.end(), [](double a, double b) { return b - a <= kSameParam; }),
                params.end());
        }

        /** What the limits say of the CS path from a channel point. */
        enum class Verdict
        {
            Unreachable,
            Allowed,
            Refused
        };

        using Excess = std::function<double(const CsPath &)>;

        /** The limits' excess on the CS path from parameter \e u (allowed where <= 0); NaN
            where the target is not reachable from there. */
        double excessAt(const CsPath &insertion, double u, const Eigen::Vector3d &target, const Excess &excess)
        {
            const CsPath path = shortestCsPath(insertion.frameAt(u), target, insertion.arc.radius);
            return path.reachable ? excess(path) : std::numeric_limits<double>::quiet_NaN();
        }

        Verdict verdictOf(double excess)
        {
            if (std::isnan(excess))
                return Verdict::Unreachable;
            return excess > 0.0 ? Verdict::Refused : Verdict::Allowed;
        }

        /** The change of verdict in [a, b] (allowed at one end alone): its allowed end, to
            kSameParam, and the verdict just past it. Bisected while the other side is out of
            reach, then solved on the excess (continuous where reachable) by TOMS 748. */
        std::pair<double, Verdict> allowedEnd(const CsPath &insertion, double a, double b, bool allowedAtA,
                                              const Eigen::Vector3d &target, const Excess &excess)
        {
            const auto at = [&](double u) { return excessAt(insertion, u, target, excess); };
            double in = allowedAtA ? a : b, out = allowedAtA ? b : a;
            double outExcess = at(out);
            while (verdictOf(outExcess) == Verdict::Unreachable)
            {
                const double middle = 0.5 * (in + out);
                if (!(std::abs(out - in) > kSameParam) || middle == in || middle == out)
                    return {in, Verdict::Unreachable};
                const double e = at(middle);
                if (verdictOf(e) == Verdict::Allowed)
                    in = middle;
                else
                    std::tie(out, outExcess) = std::make_pair(middle, e);
            }
            const double inExcess = at(in);
            if (!(std::abs(out - in) > kSameParam) || inExcess == 0.0)
                return {in, Verdict::Refused};
            // Out of reach counts as refused inside the bracket: its ends are reachable.
            const auto f = [&](double u) {
                const double e = at(u);
                return std::isnan(e) ? 1.0 : e;
            };
            boost::uintmax_t iterations = 40;
            const double lo = std::min(in, out), hi = std::max(in, out);
            const auto [left, right] = boost::math::tools::toms748_solve(
                f, lo, hi, in < out ? inExcess : outExcess, in < out ? outExcess : inExcess,
                [](double x, double y) { return std::abs(y - x) <= kSameParam; }, iterations);
            // The bracket's allowed end (the start of the search if round-off refuses both).
            const double near = in < out ? left : right, far = in < out ? right : left;
            if (verdictOf(at(near)) == Verdict::Allowed)
                return {near, Verdict::Refused};
            if (verdictOf(at(far)) == Verdict::Allowed)
                return {far, Verdict::Refused};
            return {in, Verdict::Refused};
        }

        /** The end of an allowed stretch between \e a and \e b (allowed at \e a alone if
            \e allowedAtA, else at \e b alone), into \e out where a limit, not the torus, ends the
            stretch and L falls towards that end (a minimum of L over the allowed points). */
        void addLimitEnd(const CsPath &insertion, double a, double b, bool allowedAtA, const Eigen::Vector3d &target,
                         const Excess &excess, std::vector<double> &out)
        {
            const auto [end, past] = allowedEnd(insertion, a, b, allowedAtA, target, excess);
            const double slope = boundedTurningSlope(insertion, end, target);
            if (past == Verdict::Refused && (allowedAtA ? slope < 0.0 : slope > 0.0))
                out.push_back(end);
        }

        /** The ends of allowed stretches that lie wholly between two scan points, both refused:
            where the scan's excess has a refused local minimum, the excess's least value
            between the neighbouring points is sought (Brent), and where it is allowed, the
            stretch about it gives its two ends (addLimitEnd()). */
        void narrowStretchEnds(const CsPath &insertion, const std::vector<double> &points,
                               const std::vector<double> &excesses, const Eigen::Vector3d &target, const Excess &excess,
                               std::vector<double> &out)
        {
            constexpr int kBits = 40;  // the least excess to about 1e-12 of the bracket
            const std::size_t n = points.size();
            const auto refused = [&](std::size_t i) { return verdictOf(excesses[i]) == Verdict::Refused; };
            const auto below = [&](std::size_t j, std::size_t i) { return refused(j) && excesses[j] < excesses[i]; };
            for (std::size_t i = 0; i < n; ++i)
            {
                if (!refused(i) || (i > 0 && (!refused(i - 1) || below(i - 1, i))) ||
                    (i + 1 < n && (!refused(i + 1) || below(i + 1, i))))
                    continue;
                const double lo = points[i > 0 ? i - 1 : i], hi = points[i + 1 < n ? i + 1 : i];
                if (!(hi - lo > kSameParam))
                    continue;
                const auto f = [&](double u) {
                    const double e = excessAt(insertion, u, target, excess);
                    return std::isnan(e) ? std::numeric_limits<double>::max() : e;
                };
                boost::uintmax_t iterations = 100;
                const double least = boost::math::tools::brent_find_minima(f, lo, hi, kBits, iterations).first;
                if (verdictOf(excessAt(insertion, least, target, excess)) != Verdict::Allowed)
                    continue;
                addLimitEnd(insertion, lo, least, false, target, excess, out);
                addLimitEnd(insertion, least, hi, true, target, excess, out);
            }
        }

        /** The ends of the allowed stretches of [0, upTo] where a limit, not the torus, ends
            them and L falls towards it. The scan's points: every kScanStep and \e candidates. */
        void limitEnds(const CsPath &insertion, double upTo, const Eigen::Vector3d &target, const Excess &excess,
                       std::vector<double> &out)
        {
            if (!(upTo > kSameParam))
                return;
            std::vector<double> points(out);
            // Every kScanStep along the arc, and as often along the straight piece, up to
            // kMostStraightScanSteps: a long one is scanned in as many steps.
            const double arcEnd = std::min(upTo, insertion.arc.angle);
            const auto addSteps = [&points](double from, double to, double most) {
                const unsigned n = unsigned(std::clamp(std::ceil((to - from) / kScanStep), 2.0, most));
                for (unsigned i = 0; i <= n; ++i)
                    points.push_back(i == n ? to : from + (to - from) * double(i) / double(n));
            };
            if (arcEnd > 0.0)
                addSteps(0.0, arcEnd, std::numeric_limits<double>::infinity());
            if (upTo > arcEnd)
                addSteps(arcEnd, upTo, kMostStraightScanSteps);
            std::sort(points.begin(), points.end());
            std::vector<double> excesses(points.size());
            for (std::size_t i = 0; i < points.size(); ++i)
                excesses[i] = excessAt(insertion, points[i], target, excess);
            bool previous = verdictOf(excesses.front()) == Verdict::Allowed;
            for (std::size_t i = 1; i < points.size(); ++i)
            {
                const bool now = verdictOf(excesses[i]) == Verdict::Allowed;
                if (now != previous)
                    addLimitEnd(insertion, points[i - 1], points[i], previous, target, excess, out);
                previous = now;
            }
            narrowStretchEnds(insertion, points, excesses, target, excess, out);
        }
    }  // namespace

    std::vector<double> boundedTurningPoints(const CsPath &insertion, double upTo, const Eigen::Vector3d &target)
    {
        std::vector<double> params;
        params.reserve(8);
        const Arc &arc = insertion.arc;
        upTo = std::min(upTo, insertion.endParam());
        if (arc.angle == 0.0 && insertion.straight == 0.0)
            params.push_back(0.0);  // a single point
        if (arc.angle > 0.0)
            onArc(arc, std::min(upTo, arc.angle), target, params);
        if (insertion.straight > 0.0 && upTo > arc.angle)
        {
            const double along = upTo >= insertion.endParam() ? insertion.straight : (upTo - arc.angle) * arc.radius;
            std::vector<double> lengths;
            onStraight(insertion.frameAt(arc.angle), along, arc.radius, target, lengths);
            for (double s : lengths)
                params.push_back(s >= insertion.straight ? insertion.endParam() : arc.angle + s / arc.radius);
        }
        sortOnce(params);
        return params;
    }

    std::vector<double> boundedTurningPointsUnder(const CsPath &insertion, double upTo, const Eigen::Vector3d &target,
                                                  const std::function<double(const CsPath &)> &excess)
    {
        std::vector<double> params = boundedTurningPoints(insertion, upTo, target);
        // Where the limits allow every candidate they allow each piece's least L, which is one.
        const auto refused = [&](double u) {
            return verdictOf(excessAt(insertion, u, target, excess)) == Verdict::Refused;
        };
        if (std::none_of(params.begin(), params.end(), refused))
            return params;
        const std::size_t unlimited = params.size();
        limitEnds(insertion, std::min(upTo, insertion.endParam()), target, excess, params);
        if (params.size() > unlimited)
            sortOnce(params);
        return params;
    }

    double boundedTurningSlope(const CsPath &insertion, double u, const Eigen::Vector3d &target)
    {
        if (u < insertion.arc.angle || insertion.straight == 0.0)
            return slopeOnArc(insertion.arc, u, target);
        const TipFrame frame = insertion.frameAt(u);
        return slopeAt(frame.position(), frame.heading(), frame.bevel(), 0.0, target, insertion.arc.radius);
    }
}  // namespace needleplan
