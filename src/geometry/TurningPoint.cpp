#include "needleplan/geometry/TurningPoint.h"

#include "needleplan/geometry/Angles.h"

#include "TurningPointCandidates.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace needleplan
{
    namespace
    {
        /** Relative tolerance for round-off in the closed-form coefficients. */
        constexpr double kCoefficientTolerance = 1e-13;
        /** Angular tolerance (radians) for a root at the very end of the arc. */
        constexpr double kEndTolerance = 1e-12;
        /** Below this |B0| / K^2 (a target near the arc's own circle) the closed form's A0 and
            B0 have cancelled to a relative error above 1e-13, which its roots magnify (to 1e-5
            in s where the new arc is 1e-4 of a turn): there they are polished on g itself. */
        constexpr double kIllConditioned = 1e-3;
        /** The round-off of A0 and B0, relative to K^2 and to the coordinates' size over R (the
            target's offset from the centre is rounded to a few ulps of the coordinates, which
            enter A0 and B0 times R^3): ten times a few ulps. */
        constexpr double kCoefficientRoundOff = 2e-15;

        /** Maps a circle parameter to [0, angle] if it lies on the arc (with a small tolerance
            at both ends); returns a negative value otherwise. */
        double onArcParameter(double s, double angle)
        {
            const double w = wrapToTwoPi(s);
            if (w <= angle)
                return w;
            if (w <= angle + kEndTolerance)
                return angle;
            if (w >= 2.0 * kPi - kEndTolerance)
                return 0.0;
            return -1.0;
        }

        /** The spin from \e bevel to the bevel of \e next (-next.e1), about its heading (next.e2). */
        double spinTowards(const Eigen::Vector3d &bevel, const Arc &next)
        {
            return signedAngle(bevel, -next.e1, next.e2);
        }

        /** What turnAt() computes of the new arc's angle. */
        enum class NextAngle
        {
            exact,       ///< atan2, as turningPointAt()
            forwardOnly  ///< only whether it lies in (0, pi): NaN if so, else no turning point
        };

        /** wrapToTwoPi(atan2(a, x)) lies in (0, pi), the same answer without the atan2 but near
            its ends: a > 0 puts it in (0, pi], and a > 1e-9 |x| keeps it 1e-9 from both ends. */
        bool forwardAngle(double a, double x)
        {
            if (!(a > 0.0))
                return false;
            if (a > 1e-9 * std::abs(x))
                return true;
            const double angle = wrapToTwoPi(std::atan2(a, x));
            return angle > 0.0 && angle < kPi;
        }

        /** turnAt() from \e cosS = cos(s) and \e sinS = sin(s). */
        bool turnAtFrom(const Arc &arc, double s, double cosS, double sinS, const Eigen::Vector3d &target,
                        TurningPoint &out, bool withSpin, NextAngle nextAngle)
        {
            const double r = arc.radius;
            // Arc::pointAt, headingAt and bevelAt, the same expressions from one sine and cosine.
            const Eigen::Vector3d point = arc.center + r * (arc.e1 * cosS + arc.e2 * sinS);
            const Eigen::Vector3d heading = -arc.e1 * sinS + arc.e2 * cosS;
            const Eigen::Vector3d bevel = -(arc.e1 * cosS + arc.e2 * sinS);
            const Eigen::Vector3d d = target - point;
            const double a = d.dot(heading);
            const Eigen::Vector3d across = d - a * heading;
            const double b = across.norm();
            if (!(b > 1e-14 * std::max(d.norm(), r)))
                return false;                      // target on the heading line: no arc plane
            const Eigen::Vector3d m = across / b;  // new bevel: puts the target in the new arc's plane

            out.s = s;
            out.next.radius = r;
            out.next.center = point + r * m;
            out.next.e1 = -m;
            out.next.e2 = heading;
            if (nextAngle == NextAngle::exact)
                out.next.angle = wrapToTwoPi(std::atan2(a, r - b));
            else if (forwardAngle(a, r - b))
                out.next.angle = std::numeric_limits<double>::quiet_NaN();
            else
                return false;
            out.spin = withSpin ? spinTowards(bevel, out.next) : std::numeric_limits<double>::quiet_NaN();
            out.residual = std::abs(std::hypot(a, r - b) - r);
            return true;
        }

        /** turningPointAt(), with out.spin left NaN unless \e withSpin and out.next.angle as
            \e nextAngle says. */
        bool turnAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurningPoint &out, bool withSpin,
                    NextAngle nextAngle = NextAngle::exact)
        {
            return turnAtFrom(arc, s, std::cos(s), std::sin(s), target, out, withSpin, nextAngle);
        }

        void addAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurningPoints &out, bool withSpin,
                   NextAngle nextAngle)
        {
            if (out.count < out.points.size() && turnAt(arc, s, target, out.points[out.count], withSpin, nextAngle))
                ++out.count;
        }

        /** The turning points at the candidates \e s[0, count) that turningPointAt() gives. */
        TurningPoints turningPointsAt(const Arc &arc, const std::array<double, 2> &s, std::size_t count,
                                      const Eigen::Vector3d &target, bool withSpin = true,
                                      NextAngle nextAngle = NextAngle::exact)
        {
            TurningPoints out;
            for (std::size_t k = 0; k < count; ++k)
                addAt(arc, s[k], target, out, withSpin, nextAngle);
            return out;
        }
    }  // namespace

    double turningFunction(const Arc &arc, double s, const Eigen::Vector3d &target)
    {
        const Eigen::Vector3d d = target - arc.pointAt(s);
        const double a = d.dot(arc.headingAt(s));
        const double b = (d - a * arc.headingAt(s)).norm();
        return std::hypot(a, arc.radius - b) - arc.radius;
    }

    bool turningPointAt(const Arc &arc, double s, const Eigen::Vector3d &target, TurningPoint &out)
    {
        return turnAt(arc, s, target, out, true);
    }

    double spinAt(const Arc &arc, double s, const Arc &next)
    {
        return spinTowards(arc.bevelAt(s), next);
    }

    TurningPoints findTurningPoints(const Arc &arc, const Eigen::Vector3d &target)
    {
        std::array<double, 2> s{};
        const std::size_t count = detail::turningPointCandidates(arc, target, s);
        return turningPointsAt(arc, s, count, target);
    }

    namespace detail
    {
        namespace
        {
            /** With the closed form's sin(delta) for a target at distance \e rho from the arc's
                axis: true if the root psi + delta surely gives a new arc of forward
                angle at least pi. There the target's offset along the heading is a = -rho
                sin(delta) in exact arithmetic; turnAt() computes it to about 1e-15 of \e scale
                (the coordinates' size) and onArcParameter() moves s by at most 1e-12, so a
                margin a million times larger leaves its sign beyond doubt. */
            bool surelyBackward(double sinDelta, double rho, double scale)
            {
                constexpr double kLeastSine = 1e-6;
                constexpr double kMargin = 1e-9;
                return sinDelta > kLeastSine && rho * sinDelta > kMargin * scale;
            }

            /** The screen's margin on a root's direction (see candidates()). */
            constexpr double kRootDirectionMargin = 1e-9;

            /** The screen's test on an arc of at most half a turn: the root whose direction is
                (\e cosRoot, \e sinRoot), scaled by rho (\e margin: kRootDirectionMargin rho), lies
                before its start or (\e endKnown) past its end by more than round-off. */
            bool clearlyOffArc(double cosRoot, double sinRoot, double margin, bool endKnown, double endCos,
                               double endSin)
            {
                return sinRoot < -margin || (endKnown && endCos * sinRoot - endSin * cosRoot > margin);
            }

            /** The end direction is known well enough for the screen. */
            bool endKnownFor(double angle, double endCos)
            {
                return endCos == endCos && angle < kPi - 1e-3;
            }

            /** The closed form's quantities in the arc's frame (candidates()). */
            struct ClosedForm
            {
                double rho, a0, b0, scale;
            };

            /** \e rel = target - centre, \e x and \e y its components along e1 and e2. */
            ClosedForm closedForm(double r, const Eigen::Vector3d &rel, double x, double y)
            {
                const double rho2 = x * x + y * y;
                const double rho = std::sqrt(rho2);
                const double k = rel.squaredNorm() + r * r;
                const double a0 = k * (k - 4.0 * r * r) + 4.0 * r * r * rho2;
                const double b0 = 4.0 * r * rho * (k - 2.0 * r * r);
                return {rho, a0, b0, k * k};
            }

            /** The root of g in [\e lo, \e hi], where g changes sign, by bisection to the
                last bit. */
            double bisectedRoot(const Arc &arc, double lo, double hi, const Eigen::Vector3d &target)
            {
                const bool negativeBelow = turningFunction(arc, lo, target) < 0.0;
                for (int k = 0; k < 200; ++k)
                {
                    const double mid = 0.5 * (lo + hi);
                    if (!(mid > lo && mid < hi))
                        break;
                    const double g = turningFunction(arc, mid, target);
                    if (g == 0.0)
                        return mid;
                    ((g < 0.0) == negativeBelow ? lo : hi) = mid;
                }
                return 0.5 * (lo + hi);
            }

            /** \e roots' two roots on the circle found again on g itself, kept as psi -+ delta,
                and without the screen, whose directions came from the closed form. The roots are
                psi -+ delta exactly, and delta is off by less than sqrt(2 \e tolerance) from the
                closed form's round-off, so each is bracketed on its side of psi and bisected.
                Where one is not bracketed (no sign change: a double root, or none) the closed
                form's stand, or, where A0 / B0 lay beyond 1 (\e beyondOne), none: false. */
            [[gnu::cold, gnu::noinline]] bool polish(const Arc &arc, const Eigen::Vector3d &target, CircleRoots &roots,
                                                     double tolerance, bool beyondOne)
            {
                const double psi = std::atan2(roots.y, roots.x), delta = std::acos(roots.c);
                const double width = std::min(delta + std::sqrt(2.0 * tolerance), kPi);
                const double below = turningFunction(arc, psi - width, target);
                const double middle = turningFunction(arc, psi, target);
                const double above = turningFunction(arc, psi + width, target);
                roots.screen = false;
                roots.psi = psi;
                roots.delta = delta;
                if (!((below < 0.0) != (middle < 0.0) && (above < 0.0) != (middle < 0.0) && middle != 0.0))
                    return !beyondOne;
                const double first = bisectedRoot(arc, psi - width, psi, target);
                const double second = bisectedRoot(arc, psi, psi + width, target);
                roots.psi = 0.5 * (first + second);
                roots.delta = 0.5 * (second - first);
                roots.sd = std::sin(roots.delta);
                return true;
            }

            /** candidates()' first part, all that does not depend on the arc's angle. */
            CircleRoots circleRoots(const Arc &arc, const Eigen::Vector3d &target, bool screen, bool filter,
                                    bool forwardOnly)
            {
                // In the arc's frame, with T - C = (x, y, z), rho = |(x, y)|, psi = atan2(y, x)
                // and u = s - psi: a = -rho sin u and |D|^2 = K - 2 R rho cos u with
                // K = |T - C|^2 + R^2. g = 0  <=>  |D|^2 = 2 R b  <=>  |D|^4 = 4 R^2 (|D|^2 - a^2),
                // which reduces to A0 - B0 cos u = 0, A0 = K (K - 4 R^2) + 4 R^2 rho^2,
                // B0 = 4 R rho (K - 2 R^2).
                CircleRoots roots;
                const double r = arc.radius;
                const Eigen::Vector3d rel = target - arc.center;
                const double x = rel.dot(arc.e1);
                const double y = rel.dot(arc.e2);
                if (filter)
                {
                    // mayReach(arc, target), from the same x and y (ReachabilityTori.cpp).
                    const double slack = 4.0 * (1e-12 * r) * r;
                    const double lhs = rel.squaredNorm() - 3.0 * r * r - slack;
                    if (!(lhs <= 0.0 || lhs * lhs <= 4.0 * r * r * (x * x + y * y)))
                        return roots;
                }
                const ClosedForm form = closedForm(r, rel, x, y);
                const double rho = form.rho, a0 = form.a0, b0 = form.b0, scale = form.scale;
                if (std::abs(b0) <= kCoefficientTolerance * scale)
                {
                    // g does not depend on s: either no point works or (target on this very
                    // circle) every point does; then only the ends are reported.
                    if (std::abs(a0) <= kCoefficientTolerance * scale)
                        roots.kind = CircleRoots::Kind::everyPoint;
                    return roots;
                }
                // Screened: a clear miss needs no division (it would give |cosU| > 1.0099).
                if (screen && std::abs(a0) > 1.01 * std::abs(b0))
                    return roots;
                const double cosU = a0 / b0;
                // Near the circle A0 and B0 carry a round-off of a few ulps of K^2 times the
                // coordinates' size over R, so A0 / B0 may pass 1 by that over |B0| where two
                // close roots exist: they are sought there.
                const bool illConditioned = std::abs(b0) < kIllConditioned * scale;
                const double size = (target.cwiseAbs().sum() + arc.center.cwiseAbs().sum() + r) / r;
                const double tolerance =
                    illConditioned ? std::max(kCoefficientTolerance, kCoefficientRoundOff * size * scale / std::abs(b0))
                                   : kCoefficientTolerance;
                if (std::abs(cosU) > 1.0 + tolerance)
                    return roots;
                const double c = std::clamp(cosU, -1.0, 1.0);
                const double sd = std::sqrt(std::max(0.0, 1.0 - c * c));  // sin(delta)
                roots.kind = CircleRoots::Kind::roots;
                roots.x = x;
                roots.y = y;
                roots.rho = rho;
                roots.c = c;
                roots.sd = sd;
                roots.screen = screen;
                if (screen)
                {
                    // The roots' directions cos(psi -+ delta), sin(psi -+ delta) from sums of products,
                    // for the screen (candidatesOn()); off by ~1e-15, against its margin 1e-9.
                    roots.cosRoot = {x * c + y * sd, x * c - y * sd};
                    roots.sinRoot = {y * c - x * sd, y * c + x * sd};
                }
                if (illConditioned &&
                    !polish(arc, target, roots, tolerance, std::abs(cosU) > 1.0 + kCoefficientTolerance))
                    roots.kind = CircleRoots::Kind::none;  // (the one object returned: no copy)
                roots.backward =
                    forwardOnly &&
                    surelyBackward(roots.sd, rho, target.cwiseAbs().sum() + arc.center.cwiseAbs().sum() + r);
                return roots;
            }
        }  // namespace

        std::size_t candidatesOn(CircleRoots &roots, double angle, double endCos, double endSin,
                                 std::array<double, 2> &s)
        {
            std::size_t count = 0;
            if (roots.kind == CircleRoots::Kind::everyPoint)
            {
                s[count++] = 0.0;
                if (angle > 0.0)
                    s[count++] = angle;
                return count;
            }
            if (roots.kind == CircleRoots::Kind::none)
                return 0;
            if (roots.screen && angle <= kPi)
            {
                // With angle <= pi a root whose sine is below -1e-9 is beyond the end tolerances
                // (1e-12) of onArcParameter, and so is one more than 1e-9 past the end
                // direction. Scaled by rho: the signs need no division. The root psi + delta
                // is also left out where it surely turns backward.
                const bool endKnown = endKnownFor(angle, endCos);
                const double margin = kRootDirectionMargin * roots.rho;
                auto offArc = [&](int i) {
                    return clearlyOffArc(roots.cosRoot[i], roots.sinRoot[i], margin, endKnown, endCos, endSin);
                };
                if (offArc(0) && (offArc(1) || roots.backward))
                    return 0;
            }
            if (!(roots.delta == roots.delta))
            {
                roots.delta = std::acos(roots.c);
                roots.psi = std::atan2(roots.y, roots.x);
            }
            const double delta = roots.delta, psi = roots.psi;
            double on[2] = {onArcParameter(psi - delta, angle), onArcParameter(psi + delta, angle)};
            const bool single = delta == 0.0 || delta == kPi;
            if (single || (on[1] >= 0.0 && roots.backward))
                on[1] = -1.0;
            if (on[0] > on[1] && on[1] >= 0.0)
                std::swap(on[0], on[1]);
            for (double root : on)
                if (root >= 0.0)
                    s[count++] = root;
            return count;
        }

        CircleRoots screenedCircleRoots(const Arc &arc, const Eigen::Vector3d &target, bool filter)
        {
            return circleRoots(arc, target, true, filter, true);
        }

        namespace
        {
            /** The turning-point candidates, by the closed form; with \e screen, targets whose
                roots lie off the arc by far more than round-off are ruled out first, without
                acos and atan2 (\e endCos, \e endSin: the arc's end direction, or NaN); with
                \e forwardOnly, the root psi + delta is left out where it surely turns backward
                (surelyBackward): no search takes a new arc of forward angle pi or more. */
            std::size_t candidates(const Arc &arc, const Eigen::Vector3d &target, std::array<double, 2> &s, bool screen,
                                   bool filter, double endCos, double endSin, bool forwardOnly)
            {
                CircleRoots roots = circleRoots(arc, target, screen, filter, forwardOnly);
                return candidatesOn(roots, arc.angle, endCos, endSin, s);
            }
        }  // namespace

        std::size_t turningPointCandidates(const Arc &arc, const Eigen::Vector3d &target, std::array<double, 2> &s)
        {
            constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
            return candidates(arc, target, s, false, false, kUnknown, kUnknown, false);
        }

        std::size_t screenedTurningPointCandidates(const Arc &arc, const Eigen::Vector3d &target, bool filter,
                                                   double endCos, double endSin, std::array<double, 2> &s)
        {
            return candidates(arc, target, s, true, filter, endCos, endSin, true);
        }

        void markPossibleTurns(const Arc &arc, double endCos, double endSin, const PointColumns &points,
                               std::vector<std::uint64_t> &possible)
        {
            // candidates()' quantities, summed in another order than there (they agree to about
            // 1e-15), with margins far above that: B0^2 = 16 R^2 rho^2 (K - 2 R^2)^2 from rho^2,
            // a ratio A0^2 / B0^2 above 1.0202 (not 1.01^2 = 1.0201) for the clear miss, and
            // |A0| above 1e-12 K^2 to keep out the target on the arc's own circle, for which it
            // reports the ends. The roots' directions as its screen takes them, with 1000 times
            // its margin and sin(delta) above 1e-4, so that the round-off of sin(delta) near a
            // double root cannot matter; the backward root with ten times surelyBackward()'s.
            constexpr double kClearMissSquared = 1.0202;
            constexpr double kNotOnCircle = 1e-12;
            constexpr double kDirectionMargin = 1e-6;
            constexpr double kLeastSine = 1e-4;
            constexpr double kBackwardMargin = 1e-8;
            const std::size_t n = points.x.size();
            possible.resize(n);
            const double *__restrict px0 = points.x.data(), *__restrict py0 = points.y.data(),
                                     *__restrict pz0 = points.z.data();
            std::uint64_t *__restrict out = possible.data();
            const double r = arc.radius, r2 = r * r;
            const double cx = arc.center.x(), cy = arc.center.y(), cz = arc.center.z();
            const double e1x = arc.e1.x(), e1y = arc.e1.y(), e1z = arc.e1.z();
            const double e2x = arc.e2.x(), e2y = arc.e2.y(), e2z = arc.e2.z();
            const double centreSize = arc.center.cwiseAbs().sum() + r;
            const std::uint64_t screened = arc.angle <= kPi;
            const std::uint64_t endKnown = endCos == endCos && arc.angle < kPi - 1e-3;
            for (std::size_t i = 0; i < n; ++i)
            {
                const double px = px0[i] - cx, py = py0[i] - cy, pz = pz0[i] - cz;
                const double x = px * e1x + py * e1y + pz * e1z;
                const double y = px * e2x + py * e2y + pz * e2z;
                const double rho2 = x * x + y * y;
                const double k = px * px + py * py + pz * pz + r2;
                const double a0 = k * (k - 4.0 * r2) + 4.0 * r2 * rho2;
                const double kk = k - 2.0 * r2;
                // Every test as an integer, no branch: the loop needs none.
                const std::uint64_t clearMiss = a0 * a0 > kClearMissSquared * (16.0 * r2 * rho2 * kk * kk);
                const std::uint64_t offCircle = std::abs(a0) > kNotOnCircle * k * k;
                const double rho = std::sqrt(rho2);
                const double b0 = 4.0 * r * rho * kk;
                // Near the circle (kIllConditioned) circleRoots() finds the roots on g itself,
                // without this screen.
                const std::uint64_t regular = std::abs(b0) > kIllConditioned * k * k;
                const double c = std::min(1.0, std::max(-1.0, a0 / b0));
                const double sd = std::sqrt(std::max(0.0, 1.0 - c * c));
                const double margin = kDirectionMargin * rho;
                const double sin0 = y * c - x * sd, cos0 = x * c + y * sd;
                const double sin1 = y * c + x * sd, cos1 = x * c - y * sd;
                const std::uint64_t off0 = (sin0 < -margin) | (endKnown & (endCos * sin0 - endSin * cos0 > margin));
                const std::uint64_t off1 = (sin1 < -margin) | (endKnown & (endCos * sin1 - endSin * cos1 > margin));
                const double size = std::abs(px0[i]) + std::abs(py0[i]) + std::abs(pz0[i]) + centreSize;
                const std::uint64_t backward1 = rho * sd > kBackwardMargin * size;
                const std::uint64_t rootsOff = screened & regular & (sd > kLeastSine) & off0 & (off1 | backward1);
                out[i] = 1u - ((clearMiss & offCircle) | rootsOff);
            }
        }

        int candidateDirections(const Arc &arc, const Eigen::Vector3d &target, double endCos, double endSin,
                                std::array<std::array<double, 2>, 2> &directions)
        {
            // The screen's directions of the roots psi -+ delta (candidates()), those it keeps,
            // normalised.
            constexpr double kLeastSine = 1e-6;  // below, sin(delta) has lost too many digits
            if (arc.angle > kPi)
                return -1;  // the screen needs an arc of at most half a turn
            const Eigen::Vector3d rel = target - arc.center;
            const double x = rel.dot(arc.e1);
            const double y = rel.dot(arc.e2);
            const ClosedForm form = closedForm(arc.radius, rel, x, y);
            const double rho = form.rho, a0 = form.a0, b0 = form.b0, scale = form.scale;
            if (std::abs(b0) < kIllConditioned * scale)
                return -1;  // near the target's own circle: its roots are polished (circleRoots)
            const double cosU = a0 / b0;
            if (std::abs(cosU) > 1.0 + kCoefficientTolerance)
                return 0;
            const double c = std::clamp(cosU, -1.0, 1.0);
            const double sd = std::sqrt(std::max(0.0, 1.0 - c * c));
            if (sd < kLeastSine)
                return -1;
            const double cosRoot[2] = {x * c + y * sd, x * c - y * sd};
            const double sinRoot[2] = {y * c - x * sd, y * c + x * sd};
            const bool endKnown = endKnownFor(arc.angle, endCos);
            const double margin = kRootDirectionMargin * rho;
            const double size = target.cwiseAbs().sum() + arc.center.cwiseAbs().sum() + arc.radius;
            int count = 0;
            for (int i = 0; i < 2; ++i)
                if (!clearlyOffArc(cosRoot[i], sinRoot[i], margin, endKnown, endCos, endSin) &&
                    !(i == 1 && surelyBackward(sd, rho, size)))
                    directions[std::size_t(count++)] = {cosRoot[i] / rho, sinRoot[i] / rho};
            return count;
        }

        TurningPoints screenedTurningPointsWithoutSpin(const Arc &arc, const Eigen::Vector3d &target, double endCos,
                                                       double endSin)
        {
            std::array<double, 2> s{};
            const std::size_t count = candidates(arc, target, s, true, false, endCos, endSin, true);
            return turningPointsAt(arc, s, count, target, false);
        }

        TurningPoints screenedAimingTurns(const Arc &arc, const Eigen::Vector3d &point, double endCos, double endSin)
        {
            std::array<double, 2> s{};
            const std::size_t count = candidates(arc, point, s, true, false, endCos, endSin, true);
            return turningPointsAt(arc, s, count, point, false, NextAngle::forwardOnly);
        }

        bool aimingTurnAt(const Arc &arc, double s, double cosS, double sinS, const Eigen::Vector3d &point,
                          TurningPoint &out)
        {
            return turnAtFrom(arc, s, cosS, sinS, point, out, false, NextAngle::forwardOnly);
        }

        TurningPoints turningPointsWithoutSpin(const Arc &arc, const Eigen::Vector3d &target)
        {
            std::array<double, 2> s{};
            constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
            const std::size_t count = candidates(arc, target, s, false, false, kUnknown, kUnknown, true);
            return turningPointsAt(arc, s, count, target, false);
        }
    }  // namespace detail
}  // namespace needleplan
