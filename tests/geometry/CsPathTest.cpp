// The shortest path of curvature <= 1/R from a tip pose to a point (CS, docs/geometry.md): the
// closed form against an independent replay (Eigen AngleAxis kinematics) and against a dense
// brute force over planar two-piece paths, arc + line and arc + arc, bending either way.
#include "needleplan/geometry/CsPath.h"
#include "needleplan/geometry/TipFrame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace needleplan;

namespace
{
    // The test's own constants and kinematics: nothing below calls the library except the two
    // functions under test and the TipFrame constructor.
    const double kPiT = std::acos(-1.0);
    const double kTwoPiT = 2.0 * kPiT;
    const double kInf = std::numeric_limits<double>::infinity();

    /** The point in the plane of the heading and the point: x along t, y >= 0 across it. */
    struct Planar
    {
        double x{0.0};
        double y{0.0};
    };

    Planar planarOf(const TipFrame &from, const Eigen::Vector3d &q)
    {
        const Eigen::Vector3d d = q - from.position();
        Planar planar;
        planar.x = d.dot(from.heading());
        planar.y = (d - planar.x * from.heading()).norm();
        return planar;
    }

    /** Distance from the point to the centre (0, R) of the circle on its side of the heading:
        below R exactly when the point is inside the horn torus. */
    double centreDistance(const Planar &planar, double radius)
    {
        return std::hypot(planar.x, planar.y - radius);
    }

    // ---- The planar brute force. Start at the origin, heading +x; the target (x, y), y >= 0.
    // A first arc of radius R bends to side +1 (towards +y, the point's side) or -1 (away).

    struct ArcEnd
    {
        double ex, ey;  // end point
        double hx, hy;  // end heading
    };

    ArcEnd firstArcEnd(double radius, double side, double sweep)
    {
        const double half = std::sin(0.5 * sweep);
        return {radius * std::sin(sweep), side * 2.0 * radius * half * half, std::cos(sweep),
                side * std::sin(sweep)};
    }

    struct Candidate
    {
        double length{kInf};
        double miss{0.0};  // distance by which the candidate may miss the point (root-solve residue)
    };

    /** Arc + line: the straight piece from the arc's end along its end heading must pass through
        the point, a root of g(sweep) = cross(heading, point - end). A coarse scan over the sweep
        finds sign changes and the near-double roots (local extremes of g refined by golden-section
        search, the point at or near the circle), then bisection solves them to round-off. Every
        root with the point ahead on the line is a path; it records each in \e all. */
    Candidate arcLineBrute(const Planar &target, double radius, double side, int samples,
                           std::vector<Candidate> *all = nullptr)
    {
        const double scale = radius + std::hypot(target.x, target.y);
        auto g = [&](double sweep) {
            const ArcEnd e = firstArcEnd(radius, side, sweep);
            return e.hx * (target.y - e.ey) - e.hy * (target.x - e.ex);
        };
        Candidate best;
        auto consider = [&](double sweep) {
            sweep = std::fmod(sweep, kTwoPiT);
            if (sweep < 0.0)
                sweep += kTwoPiT;
            const ArcEnd e = firstArcEnd(radius, side, sweep);
            const double dx = target.x - e.ex, dy = target.y - e.ey;
            const double along = e.hx * dx + e.hy * dy;
            const double across = e.hx * dy - e.hy * dx;
            if (along < -1e-7 * scale)
                return;  // the line would run backwards
            Candidate c;
            c.length = radius * sweep + std::max(0.0, along);
            c.miss = std::abs(across) + std::max(0.0, -along);
            if (all)
                all->push_back(c);
            if (c.length < best.length)
                best = c;
        };
        auto bisect = [&](double lo, double hi) {
            double glo = g(lo);
            for (int k = 0; k < 200 && hi - lo > 1e-16 * (1.0 + std::abs(hi)); ++k)
            {
                const double mid = 0.5 * (lo + hi);
                const double gm = g(mid);
                if ((gm < 0.0) == (glo < 0.0))
                {
                    lo = mid;
                    glo = gm;
                }
                else
                    hi = mid;
            }
            consider(0.5 * (lo + hi));
        };
        auto golden = [&](double lo, double hi, double sign) {
            const double r = 0.5 * (std::sqrt(5.0) - 1.0);
            double a = lo, b = hi;
            double c = b - r * (b - a), d = a + r * (b - a);
            double fc = sign * g(c), fd = sign * g(d);
            for (int k = 0; k < 120 && b - a > 1e-15; ++k)
            {
                if (fc < fd)
                {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - r * (b - a);
                    fc = sign * g(c);
                }
                else
                {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + r * (b - a);
                    fd = sign * g(d);
                }
            }
            return 0.5 * (a + b);
        };

        const double step = kTwoPiT / samples;
        std::vector<double> gs(samples);
        for (int j = 0; j < samples; ++j)
            gs[j] = g(step * j);
        for (int j = 0; j < samples; ++j)
        {
            const int next = (j + 1) % samples, prev = (j + samples - 1) % samples;
            const double here = step * j;
            if (gs[j] == 0.0)
                consider(here);
            if ((gs[j] < 0.0) != (gs[next] < 0.0) && gs[next] != 0.0 && gs[j] != 0.0)
                bisect(here, here + step);
            for (double sign : {1.0, -1.0})  // local minimum of sign * g: a root may hide in it
            {
                if (sign * gs[j] > sign * gs[prev] || sign * gs[j] > sign * gs[next])
                    continue;
                const double m = golden(here - step, here + step, sign);
                const double gm = g(m);
                if (std::abs(gm) <= 2e-10 * radius)  // the point on the circle, to the closed
                    consider(m);                      // form's documented round-off band
                else if ((gm < 0.0) != (gs[j] < 0.0) || (gm < 0.0) != (gs[prev] < 0.0) ||
                         (gm < 0.0) != (gs[next] < 0.0))
                {
                    if ((gm < 0.0) != (gs[prev] < 0.0))
                        bisect(here - step, m);
                    if ((gm < 0.0) != (gs[next] < 0.0))
                        bisect(m, here + step);
                }
            }
        }
        return best;
    }

    /** Arc + arc: for each sampled first sweep, the second piece is the one circle (or line)
        tangent to the end heading through the point, solved exactly; it is a path when its
        curvature is at most 1/R (either sense). Returns the shortest; \e worst gets the most
        negative (length - reference) over all candidates. */
    double arcArcBrute(const Planar &target, double radius, double side, int samples, double reference,
                       double &worst)
    {
        double best = kInf;
        for (int j = 0; j < samples; ++j)
        {
            const double sweep = kTwoPiT * j / samples;
            const ArcEnd e = firstArcEnd(radius, side, sweep);
            const double dx = target.x - e.ex, dy = target.y - e.ey;
            const double d2 = dx * dx + dy * dy;
            const double along = e.hx * dx + e.hy * dy;
            const double across = std::abs(e.hx * dy - e.hy * dx);
            double second = 0.0;
            if (d2 > 0.0)
            {
                if (2.0 * across * radius > d2 * (1.0 + 1e-9))
                    continue;  // curvature 2 across / d^2 above 1/R
                if (across == 0.0)
                    second = along > 0.0 ? std::sqrt(d2) : kInf;
                else
                    second = std::atan2(across, along) * d2 / across;  // half-sweep times 2 rho
            }
            const double length = radius * sweep + second;
            best = std::min(best, length);
            worst = std::min(worst, length - reference);
        }
        return best;
    }

    // ---- The independent replay: spin about t, rotate about the arc's centre, go straight.

    Eigen::Vector3d replayEnd(const TipFrame &from, const CsPath &path, double radius)
    {
        const Eigen::Vector3d t = from.heading();
        const Eigen::Vector3d bevel = Eigen::AngleAxisd(path.spin, t) * from.bevel();
        const Eigen::Vector3d centre = from.position() + radius * bevel;
        const Eigen::Vector3d axis = t.cross(bevel).normalized();  // turns t towards the bevel
        const Eigen::AngleAxisd turn(path.arc.angle, axis);
        const Eigen::Vector3d arcEnd = centre + turn * (from.position() - centre);
        return arcEnd + path.straight * (turn * t);
    }

    struct Stats
    {
        int reachable{0};
        int unreachable{0};
        int arcArcRuns{0};
        int awayFound{0};
        double worstArcLine{kInf};   // min over candidates of (length + miss - closed) / scale
        double worstArcArc{kInf};    // min over candidates of (length - closed) / scale
        double maxLineGap{0.0};      // max (best arc+line - closed) / scale
        double maxArcArcGap{0.0};    // max (best arc+arc - closed) / scale
        double maxEndMiss{0.0};      // max replay miss / R
    };

    /** Every check of one pose and point. The brute force runs when \e arcLine / \e arcArc. */
    void checkCase(const TipFrame &from, const Eigen::Vector3d &q, double radius, bool arcLine, bool arcArc,
                   Stats &stats)
    {
        SCOPED_TRACE(testing::Message() << "p = " << from.position().transpose() << ", t = "
                                        << from.heading().transpose() << ", b = " << from.bevel().transpose()
                                        << ", q = " << q.transpose() << ", R = " << radius);
        const Planar planar = planarOf(from, q);
        const double dc = centreDistance(planar, radius);
        const CsPath path = shortestCsPath(from, q, radius);
        const double length = shortestCsLength(from, q, radius);

        // (c) Inside the horn torus (beyond the documented 1e-10 R round-off band): not reached.
        if (dc < radius * (1.0 - 1e-9))
        {
            ++stats.unreachable;
            EXPECT_FALSE(path.reachable) << "dc / R - 1 = " << dc / radius - 1.0;
            EXPECT_EQ(length, kInf);
            // The towards-bending arc + line family has no member there either.
            if (arcLine)
                EXPECT_EQ(arcLineBrute(planar, radius, 1.0, 64).length, kInf);
            return;
        }
        if (dc >= radius * (1.0 - 1e-11))
            EXPECT_TRUE(path.reachable) << "dc / R - 1 = " << dc / radius - 1.0;
        if (!path.reachable)
        {
            EXPECT_EQ(length, kInf);
            return;
        }
        ++stats.reachable;

        // (a) The path as returned, and replayed with the test's own kinematics.
        EXPECT_GT(path.spin, -kPiT);
        EXPECT_LE(path.spin, kPiT);
        EXPECT_EQ(path.arc.radius, radius);
        EXPECT_GE(path.arc.angle, 0.0);
        EXPECT_LT(path.arc.angle, kTwoPiT);
        EXPECT_GE(path.straight, 0.0);
        EXPECT_EQ(path.length(), path.arc.length() + path.straight);
        EXPECT_NEAR(length, path.length(), 1e-12 * path.length() + 1e-300);
        const Eigen::Vector3d d = q - from.position();
        const double roundOff = 4e-15 * (from.position().norm() + d.norm());
        const Eigen::Vector3d end = replayEnd(from, path, radius);
        const double miss = (end - q).norm();
        EXPECT_LE(miss, 1e-9 * radius + roundOff);
        stats.maxEndMiss = std::max(stats.maxEndMiss, miss / radius);
        EXPECT_LE((path.end() - end).norm(), 1e-9 * radius + roundOff);
        // It starts at the tip with the tip's heading, and bends towards the point.
        EXPECT_LE((path.arc.start() - from.position()).norm(), 1e-12 * radius + roundOff);
        EXPECT_LE((path.arc.e2 - from.heading()).norm(), 1e-12);
        const Eigen::Vector3d bevel = Eigen::AngleAxisd(path.spin, from.heading()) * from.bevel();
        EXPECT_GE(d.dot(bevel), -1e-9 * (radius + d.norm()));
        EXPECT_LE((path.arc.center - (from.position() + radius * bevel)).norm(), 1e-12 * radius + roundOff);

        // (b) The brute force in the plane of t and the point: nothing shorter, and its best is
        // the closed form.
        const double scale = std::max(radius, length);
        if (arcLine)
        {
            std::vector<Candidate> all;
            const Candidate towards = arcLineBrute(planar, radius, 1.0, 64, &all);
            const Candidate away = arcLineBrute(planar, radius, -1.0, 64, &all);
            for (const Candidate &c : all)
            {
                EXPECT_GE(c.length + c.miss, length - 1e-9 * scale) << "miss " << c.miss;
                stats.worstArcLine = std::min(stats.worstArcLine, (c.length + c.miss - length) / scale);
            }
            if (away.length < kInf)
                ++stats.awayFound;
            const double best = std::min(towards.length, away.length);
            ASSERT_LT(best, kInf) << "no arc + line path found";
            EXPECT_LE(best - length, 1e-6 * scale);
            stats.maxLineGap = std::max(stats.maxLineGap, (best - length) / scale);
            EXPECT_LE(towards.length, away.length + 1e-9 * scale);  // bending away is never better
        }
        if (arcArc)
        {
            ++stats.arcArcRuns;
            double worst = kInf;
            const double best = std::min(arcArcBrute(planar, radius, 1.0, 2048, length, worst),
                                         arcArcBrute(planar, radius, -1.0, 2048, length, worst));
            EXPECT_GE(worst, -1e-9 * scale);
            stats.worstArcArc = std::min(stats.worstArcArc, worst / scale);
            EXPECT_LE(best - length, 1e-3 * scale);
            stats.maxArcArcGap = std::max(stats.maxArcArcGap, (best - length) / scale);
        }
    }

    /** A random tip pose: position in a cube of side 4R, orientation from a random unit
        quaternion (t its z axis, b its x axis). */
    TipFrame randomPose(std::mt19937 &rng, double radius)
    {
        std::normal_distribution<double> normal;
        std::uniform_real_distribution<double> cube(-2.0, 2.0);
        Eigen::Quaterniond rotation(normal(rng), normal(rng), normal(rng), normal(rng));
        rotation.normalize();
        const Eigen::Matrix3d m = rotation.toRotationMatrix();
        const Eigen::Vector3d p(cube(rng) * radius, cube(rng) * radius, cube(rng) * radius);
        return TipFrame(p, m.col(2), m.col(0));
    }

    Eigen::Vector3d randomUnit(std::mt19937 &rng)
    {
        std::normal_distribution<double> normal;
        Eigen::Vector3d v;
        do
            v = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        while (v.norm() < 1e-6);
        return v.normalized();
    }

    /** Unit direction across the heading at angle phi about it, from the bevel. */
    Eigen::Vector3d acrossDirection(const TipFrame &from, double phi)
    {
        return std::cos(phi) * from.bevel() + std::sin(phi) * from.heading().cross(from.bevel());
    }

    /** The point of kind \e kind (0-9) for the pose: generic, ahead, behind on the line, on the
        torus, 1e-6 outside or inside it, far, behind, nearly ahead. */
    Eigen::Vector3d randomTarget(std::mt19937 &rng, const TipFrame &from, double radius, int kind)
    {
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const Eigen::Vector3d &p = from.position(), &t = from.heading();
        const double phi = kTwoPiT * unit(rng);
        const double sweep = kTwoPiT * unit(rng);
        const Eigen::Vector3d n = acrossDirection(from, phi);
        const Eigen::Vector3d onCircle = radius * (std::sin(sweep) * t - std::cos(sweep) * n);  // from the centre
        switch (kind)
        {
        case 0:
        case 1:
            return p + 4.0 * radius * std::cbrt(unit(rng)) * randomUnit(rng);
        case 2:
            return p + radius * (0.01 + 5.0 * unit(rng)) * t;
        case 3:
            return p - radius * (0.01 + 5.0 * unit(rng)) * t;
        case 4:
            return p + radius * n + onCircle;
        case 5:
            return p + radius * n + (1.0 + 1e-6) * onCircle;
        case 6:
            return p + radius * n + (1.0 - 1e-6) * onCircle;
        case 7:
            return p + radius * (20.0 + 80.0 * unit(rng)) * randomUnit(rng);
        case 8:
        {
            Eigen::Vector3d v = randomUnit(rng);
            if (v.dot(t) > 0.0)
                v -= 2.0 * v.dot(t) * t;
            return p + radius * (0.01 + 4.0 * unit(rng)) * v;
        }
        default:
            return p + radius * (0.01 + 5.0 * unit(rng)) * t + radius * std::pow(10.0, -13.0 + 8.0 * unit(rng)) * n;
        }
    }
}  // namespace

TEST(CsPath, PublishedCheckValue)
{
    // Tip at the origin heading +z, target (0.5, 0, 1.5), R = 1.5 (issue 14).
    const double radius = 1.5;
    const Eigen::Vector3d q(0.5, 0.0, 1.5);
    const std::vector<Eigen::Vector3d> bevels = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                                 -Eigen::Vector3d::UnitX()};
    for (const Eigen::Vector3d &bevel : bevels)
    {
        const TipFrame from(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), bevel);
        const CsPath path = shortestCsPath(from, q, radius);
        ASSERT_TRUE(path.reachable);
        EXPECT_NEAR(path.length(), 1.59219, 1e-5);
        EXPECT_NEAR(shortestCsLength(from, q, radius), 1.59219, 1e-5);
        EXPECT_LE((replayEnd(from, path, radius) - q).norm(), 1e-12);
        EXPECT_GT(path.straight, 0.0);
    }
    // The one arc tangent to the heading through the point (curvature 2 across / |d|^2 = 0.4,
    // within 1/R): the test computes it itself and it is longer.
    const double across = 0.5, along = 1.5, d2 = across * across + along * along;
    const double rho = d2 / (2.0 * across);
    ASSERT_GE(rho, radius);
    const double singleArc = rho * 2.0 * std::atan2(across, along);
    EXPECT_NEAR(singleArc, 1.60875, 1e-5);
    EXPECT_GT(singleArc, shortestCsLength(TipFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                                   Eigen::Vector3d::UnitX()),
                                          q, radius) + 1e-2);
}

TEST(CsPath, SeededBatteryAgainstReplayAndBruteForce)
{
    std::mt19937 rng(20240614u);
    std::uniform_real_distribution<double> logRadius(std::log(0.1), std::log(10.0));
    Stats stats;
    const int cases = 10000;
    for (int i = 0; i < cases; ++i)
    {
        const double radius = std::exp(logRadius(rng));
        const TipFrame from = randomPose(rng, radius);
        const Eigen::Vector3d q = randomTarget(rng, from, radius, i % 10);
        checkCase(from, q, radius, true, i % 20 == 0 || i % 20 == 5, stats);
        if (HasFailure())
            break;  // one case's messages are enough
    }
    // The battery covers what it claims to.
    EXPECT_GE(stats.reachable + stats.unreachable, cases);
    EXPECT_GE(stats.unreachable, cases / 10);   // kind 6 at least
    EXPECT_GE(stats.reachable, cases / 2);
    EXPECT_GE(stats.arcArcRuns, 500);
    EXPECT_GT(stats.awayFound, stats.reachable / 2);
    std::printf("CS battery: %d reachable, %d inside; arc+arc runs %d; worst (brute - closed)/scale: arc+line %.3g, "
                "arc+arc %.3g; best gap: arc+line %.3g, arc+arc %.3g; max end miss %.3g R\n",
                stats.reachable, stats.unreachable, stats.arcArcRuns, stats.worstArcLine, stats.worstArcArc,
                stats.maxLineGap, stats.maxArcArcGap, stats.maxEndMiss);
}

TEST(CsPath, TargetAtTheTip)
{
    std::mt19937 rng(7u);
    for (int i = 0; i < 50; ++i)
    {
        const TipFrame from = randomPose(rng, 1.0);
        const CsPath path = shortestCsPath(from, from.position(), 0.8);
        ASSERT_TRUE(path.reachable);
        EXPECT_EQ(path.length(), 0.0);
        EXPECT_EQ(shortestCsLength(from, from.position(), 0.8), 0.0);
        EXPECT_EQ(path.spin, 0.0);
    }
}

TEST(CsPath, APointWithinRoundOffBehindTheTipIsAtTheTipNotAFullLoopAway)
{
    // A point computed at the tip carries round-off in any direction, also a hair behind it
    // along the heading (here up to 1e-13 R). It is the tip itself: no arc, no loop. Read
    // literally, the closed form's sweep for it is -0 plus round-off, which wraps to just below
    // 2 pi: a needle would be told to turn a whole circle (2 pi R of tissue) to reach its own tip.
    std::mt19937 rng(9u);
    std::uniform_real_distribution<double> behind(1e-16, 1e-13);
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
    for (int i = 0; i < 300; ++i)
    {
        const double radius = 0.5 + i * 0.01;
        // Axis-aligned frames keep the point exactly on the heading line, random ones put
        // round-off across it too.
        const TipFrame from =
            i % 2 ? TipFrame(Eigen::Vector3d(1.0, -2.0, 0.5), axes[i % 3], axes[(i + 1) % 3]) : randomPose(rng, radius);
        const Eigen::Vector3d q = from.position() - behind(rng) * radius * from.heading();
        const CsPath path = shortestCsPath(from, q, radius);
        ASSERT_TRUE(path.reachable) << i;
        EXPECT_LE(path.arc.angle, 1e-12) << i;
        EXPECT_LE(path.length(), 1e-12 * radius) << i;
        EXPECT_LE(shortestCsLength(from, q, radius), 1e-12 * radius) << i;
        EXPECT_LE((path.end() - q).norm(), 1e-12 * radius) << i;
    }
}

TEST(CsPath, ExactlyStraightAheadIsStraight)
{
    std::mt19937 rng(8u);
    std::uniform_real_distribution<double> distance(1e-3, 50.0);
    Stats stats;
    for (int i = 0; i < 200; ++i)
    {
        const double radius = 0.5 + i * 0.01;
        // Axis-aligned frames: the point is exactly on the heading line.
        const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
        const Eigen::Vector3d t = (i % 2 ? 1.0 : -1.0) * axes[i % 3], b = axes[(i + 1) % 3];
        const TipFrame from(Eigen::Vector3d(1.0, -2.0, 0.5), t, b);
        const double u = distance(rng);
        const Eigen::Vector3d q = from.position() + u * t;
        const CsPath path = shortestCsPath(from, q, radius);
        ASSERT_TRUE(path.reachable);
        EXPECT_EQ(path.spin, 0.0);
        const double along = planarOf(from, q).x;  // u up to the round-off of p + u t - p
        EXPECT_EQ(planarOf(from, q).y, 0.0);
        EXPECT_LE(path.arc.angle, 1e-15);
        EXPECT_NEAR(path.straight, along, 1e-15 * along);
        EXPECT_NEAR(path.length(), along, 1e-14 * along);
        checkCase(from, q, radius, true, i % 10 == 0, stats);
    }
    // Random frames: the point computed ahead carries round-off across the heading.
    for (int i = 0; i < 200; ++i)
    {
        const double radius = 0.5 + i * 0.01;
        const TipFrame from = randomPose(rng, radius);
        const double u = distance(rng);
        const Eigen::Vector3d q = from.position() + u * from.heading();
        const CsPath path = shortestCsPath(from, q, radius);
        ASSERT_TRUE(path.reachable);
        EXPECT_LE(std::abs(path.spin), 1e-12);
        EXPECT_LE(path.arc.angle, 1e-12);
        EXPECT_NEAR(path.straight, u, 1e-12 * u + 1e-14 * from.position().norm());
        checkCase(from, q, radius, true, i % 10 == 0, stats);
    }
}

TEST(CsPath, BehindOnTheHeadingLine)
{
    std::mt19937 rng(9u);
    std::uniform_real_distribution<double> distance(1e-3, 20.0);
    Stats stats;
    for (int i = 0; i < 200; ++i)
    {
        const double radius = 0.3 + 0.02 * i;
        const TipFrame from =
            i % 2 ? randomPose(rng, radius)
                  : TipFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
        const double u = distance(rng);
        const Eigen::Vector3d q = from.position() - u * from.heading();
        const CsPath path = shortestCsPath(from, q, radius);
        ASSERT_TRUE(path.reachable);
        // Past a half turn: the arc must bring the heading round before the straight.
        EXPECT_GT(path.arc.angle, kPiT);
        EXPECT_GT(path.length(), kPiT * radius);
        checkCase(from, q, radius, true, i % 10 == 0, stats);
    }
}

TEST(CsPath, AxisAlignedFrames)
{
    std::mt19937 rng(10u);
    Stats stats;
    const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
    for (int i = 0; i < 600; ++i)
    {
        const Eigen::Vector3d &t = axes[i % 6];
        Eigen::Vector3d b = axes[(i / 6) % 6];
        if (std::abs(b.dot(t)) > 0.5)
            b = axes[(i % 6 + 2) % 6];
        const double radius = 1.0;
        const TipFrame from(Eigen::Vector3d::Zero(), t, b);
        ASSERT_EQ(from.heading(), t);
        const Eigen::Vector3d q = randomTarget(rng, from, radius, i % 10);
        checkCase(from, q, radius, true, i % 6 == 0, stats);
    }
    EXPECT_GT(stats.reachable, 300);
}

TEST(CsPath, VerySmallAndVeryLargeRadius)
{
    std::mt19937 rng(11u);
    for (double radius : {1e-6, 1e6})
    {
        Stats stats;
        for (int i = 0; i < 400; ++i)
        {
            // Poses and points at the needle's scale and at unit scale (far for 1e-6, mostly
            // inside the torus for 1e6, and then just ahead).
            const TipFrame from = randomPose(rng, i % 2 ? radius : 1.0);
            Eigen::Vector3d q = i % 4 < 2 ? randomTarget(rng, from, radius, i % 10)
                                          : Eigen::Vector3d(from.position() + randomUnit(rng));
            if (i % 8 == 3)  // just ahead, off the line by less than the torus allows
                q = from.position() + from.heading() + 0.1 / radius * acrossDirection(from, 1.0);
            checkCase(from, q, radius, true, i % 10 == 0, stats);
        }
        EXPECT_GT(stats.reachable, 100) << "R = " << radius;
        EXPECT_GT(stats.unreachable, 20) << "R = " << radius;
    }
}
