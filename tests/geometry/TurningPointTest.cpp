#include "needleplan/geometry/Angles.h"
#include "needleplan/geometry/TipFrame.h"
#include "needleplan/geometry/TurningPoint.h"
#include "support/RandomGeometry.h"

#include "TurningPointCandidates.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

using namespace needleplan;
using testing_support::RandomGeometry;

namespace
{
    /** An independent reference for the turning points, written from scratch here (it shares no
        formula with the library's turningFunction or findTurningPoints; only the Arc's documented
        fields are read): the point of the arc at s is Q = c + R (e1 cos s + e2 sin s), its
        heading t = -e1 sin s + e2 cos s. One spin and one arc of radius R from Q reach the target
        T iff T lies on a circle of radius R tangent to t at Q: with d = T - Q and w the length of
        d's part across t, the spin must turn the bevel to that part, u = (d - (d.t) t) / w, and
        then |d - R u| = R, i.e. h(s) = |d|^2 - 2 R w = 0. The roots of h on [0, angle] are
        bracketed by dense sampling and refined by bisection. */
    double scratchTurningCondition(const Arc &arc, double s, const Eigen::Vector3d &target)
    {
        const Eigen::Vector3d q = arc.center + arc.radius * (arc.e1 * std::cos(s) + arc.e2 * std::sin(s));
        const Eigen::Vector3d t = -arc.e1 * std::sin(s) + arc.e2 * std::cos(s);
        const Eigen::Vector3d d = target - q;
        const double across = (d - d.dot(t) * t).norm();
        return d.squaredNorm() - 2.0 * arc.radius * across;
    }

    std::vector<double> scratchRoots(const Arc &arc, const Eigen::Vector3d &target, int samples = 4000)
    {
        auto h = [&](double s) { return scratchTurningCondition(arc, s, target); };
        std::vector<double> roots;
        double s0 = 0.0, h0 = h(0.0);
        for (int k = 1; k <= samples; ++k)
        {
            const double s1 = arc.angle * k / samples, h1 = h(s1);
            if (h0 == 0.0)
                roots.push_back(s0);
            else if (h0 * h1 < 0.0)
            {
                double lo = s0, hi = s1, hlo = h0;
                for (int i = 0; i < 200 && hi - lo > 1e-15; ++i)
                {
                    const double mid = 0.5 * (lo + hi), hmid = h(mid);
                    if (hmid == 0.0)
                        lo = hi = mid;
                    else if ((hmid < 0.0) == (hlo < 0.0))
                    {
                        lo = mid;
                        hlo = hmid;
                    }
                    else
                        hi = mid;
                }
                roots.push_back(0.5 * (lo + hi));
            }
            s0 = s1;
            h0 = h1;
        }
        if (h0 == 0.0)
            roots.push_back(s0);
        return roots;
    }

    /** The target reached from arc.pointAt(s) by spinning \e spin and inserting \e angle. */
    Eigen::Vector3d reachedFrom(const Arc &arc, double s, double spin, double angle)
    {
        TipFrame tip = arc.frameAt(s);
        tip.spin(spin);
        tip.insert(angle * arc.radius, arc.radius);
        return tip.position();
    }

    /** Executes a turning point with the tip kinematics: it must land on the target. */
    void expectExecutable(const Arc &arc, const TurningPoint &tp, const Eigen::Vector3d &target)
    {
        EXPECT_LT((reachedFrom(arc, tp.s, tp.spin, tp.next.angle) - target).norm(), 1e-10 * arc.radius);
        EXPECT_LT((tp.next.end() - target).norm(), 1e-10 * arc.radius);
        EXPECT_LT((tp.next.start() - arc.pointAt(tp.s)).norm(), 1e-12 * arc.radius);
        EXPECT_LT((tp.next.e2 - arc.headingAt(tp.s)).norm(), 1e-12);  // the heading is kept
        EXPECT_LE(tp.residual, 1e-11 * arc.radius);
    }
}  // namespace

TEST(TurningPoints, ClosedFormFindsEveryRootTheReferenceSolverFinds)
{
    RandomGeometry random(20);
    int withRoots = 0, twoRoots = 0;
    for (int i = 0; i < 600; ++i)
    {
        const Arc arc = random.arc(2.0 * kPi);
        const Eigen::Vector3d target = arc.center + random.point(2.5 * arc.radius);
        const TurningPoints found = findTurningPoints(arc, target);
        const std::vector<double> reference = scratchRoots(arc, target);
        // Every sign change the reference brackets is a root the closed form reports.
        for (double r : reference)
        {
            bool matched = false;
            for (const TurningPoint &tp : found)
                matched = matched || std::abs(tp.s - r) < 1e-7;
            EXPECT_TRUE(matched) << "case " << i << ": missed root s = " << r;
        }
        // Every reported root is a real one, and no transversal root is invented.
        for (const TurningPoint &tp : found)
        {
            EXPECT_GE(tp.s, 0.0);
            EXPECT_LE(tp.s, arc.angle);
            expectExecutable(arc, tp, target);
        }
        EXPECT_GE(found.count, reference.size());
        withRoots += found.count > 0;
        twoRoots += found.count == 2;
    }
    EXPECT_GT(withRoots, 100);  // the battery exercises real cases
    EXPECT_GT(twoRoots, 10);
}

namespace
{
    /** A turning point no search takes: its new arc turns forward by pi or more (or not at all). */
    bool turnsBackward(const TurningPoint &tp)
    {
        return !(tp.next.angle > 0.0 && tp.next.angle < kPi);
    }

    /** Expects \e got to be \e expected bit for bit but for turning points that turn backward,
        which it may leave out (their number is added to \e dropped), and for the spins, which
        must be NaN, with spinAt() giving each expected spin bit for bit. */
    void expectForwardOnesOf(const Arc &arc, const TurningPoints &got, const TurningPoints &expected, int i,
                             int &dropped)
    {
        std::size_t k = 0;
        for (const TurningPoint &tp : expected)
        {
            if (k < got.count && got.points[k].s == tp.s)
            {
                TurningPoint spun = got.points[k++];
                EXPECT_TRUE(std::isnan(spun.spin)) << "case " << i;
                spun.spin = spinAt(arc, spun.s, spun.next);
                EXPECT_EQ(std::memcmp(&spun, &tp, sizeof(TurningPoint)), 0) << "case " << i << ", s " << tp.s;
                continue;
            }
            EXPECT_TRUE(turnsBackward(tp)) << "case " << i << ": a forward turning point left out, s " << tp.s;
            ++dropped;
        }
        EXPECT_EQ(k, got.count) << "case " << i << ": a turning point findTurningPoints does not give";
    }
}  // namespace

TEST(TurningPoints, ScreenedAndSpinlessTurningPointsAreFindTurningPointsBitForBit)
{
    // The screens may only skip targets that findTurningPoints finds no forward turning point
    // for, and may only leave out turning points that turn backward (no search takes those):
    // every other one the same, bit for bit, on arcs up to and beyond half a turn, on the half
    // circles the legs through waypoints are, with the end's direction given and not, and for
    // targets on, near and far from the reachable tori. Their spins come later, from spinAt(),
    // the very same doubles.
    RandomGeometry random(41);
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    int found = 0, missed = 0, backward = 0, dropped = 0;
    for (int i = 0; i < 20000; ++i)
    {
        Arc arc = random.arc(2.0 * kPi);
        if (i % 4 == 0)
            arc.angle = kPi * (1.0 - 1e-9);  // a leg through a waypoint
        const Eigen::Vector3d target =
            i % 3 == 0 ? arc.center + random.point(2.5 * arc.radius)
                       : reachedFrom(arc, random.uniform(0.0, arc.angle), random.uniform(-kPi, kPi),
                                     random.uniform(0.0, kPi)) + random.point(1e-9 * arc.radius);
        const bool endGiven = i % 2 == 0;
        const TurningPoints expected = findTurningPoints(arc, target);
        int droppedHere = 0;
        expectForwardOnesOf(arc,
                            detail::screenedTurningPointsWithoutSpin(arc, target,
                                                                     endGiven ? std::cos(arc.angle) : kUnknown,
                                                                     endGiven ? std::sin(arc.angle) : kUnknown),
                            expected, i, droppedHere);
        expectForwardOnesOf(arc, detail::turningPointsWithoutSpin(arc, target), expected, i, droppedHere);
        found += expected.count > 0;
        missed += expected.count == 0;
        backward += int(std::count_if(expected.begin(), expected.end(), turnsBackward));
        dropped += droppedHere;
    }
    EXPECT_GT(found, 5000);   // the battery has real turning points to compare
    EXPECT_GT(missed, 2000);  // and targets the screen may rule out
    // Nearly every backward turning point is left out, by each of the two (a few, near a
    // double root, are too close to call and kept).
    EXPECT_GT(backward, 2000);
    EXPECT_GT(dropped, 2 * backward * 99 / 100);
}

TEST(TurningPoints, AimingTurnsAreTheScreenedOnesThatTurnForwardBitForBit)
{
    // screenedAimingTurns() decides whether the new arc's angle lies in (0, pi) without its
    // atan2 wherever that is clear: it must keep exactly the screened turning points whose
    // angle does, each the same bit for bit but for the angle (NaN). Points diametrically
    // opposite a point of the arc, nudged along its heading by 0 to 1e-6 R either way, put the
    // angle within round-off of pi, where the decision falls back on the atan2.
    RandomGeometry random(47);
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    int kept = 0, nearHalfTurn = 0;
    for (int i = 0; i < 20000; ++i)
    {
        Arc arc = random.arc(2.0 * kPi);
        if (i % 2 == 0)
            arc.angle = kPi * (1.0 - 1e-9);  // a leg through a waypoint
        Eigen::Vector3d point = arc.center + random.point(2.5 * arc.radius);
        if (i % 3 == 0)
        {
            const double s = random.uniform(0.0, arc.angle);
            const Eigen::Vector3d heading = arc.headingAt(s);
            const Eigen::Vector3d across = heading.cross(random.point(1.0)).normalized();
            const double nudges[] = {0.0, 1e-17, -1e-17, 1e-13, -1e-13, 1e-9, -1e-9, 1e-6, -1e-6};
            point = arc.pointAt(s) + 2.0 * arc.radius * across + nudges[i % 9] * arc.radius * heading;
        }
        const double endCos = i % 4 < 2 ? std::cos(arc.angle) : kUnknown;
        const double endSin = i % 4 < 2 ? std::sin(arc.angle) : kUnknown;
        const TurningPoints aiming = detail::screenedAimingTurns(arc, point, endCos, endSin);
        std::size_t k = 0;
        for (const TurningPoint &tp : detail::screenedTurningPointsWithoutSpin(arc, point, endCos, endSin))
        {
            nearHalfTurn += std::abs(tp.next.angle - kPi) < 1e-6;
            if (!(tp.next.angle > 0.0 && tp.next.angle < kPi))
                continue;
            ASSERT_LT(k, aiming.count) << "case " << i << ": a forward turn left out, s " << tp.s;
            TurningPoint got = aiming.points[k++];
            EXPECT_TRUE(std::isnan(got.next.angle)) << "case " << i;
            got.next.angle = tp.next.angle;
            EXPECT_EQ(std::memcmp(&got, &tp, sizeof(TurningPoint)), 0) << "case " << i << ", s " << tp.s;
            ++kept;
        }
        EXPECT_EQ(k, aiming.count) << "case " << i << ": a turn that is not forward kept";
    }
    EXPECT_GT(kept, 3000);
    EXPECT_GT(nearHalfTurn, 500);  // the cases at the edge were reached
}

TEST(TurningPoints, EveryScreenedCandidateLiesAlongOneOfTheCandidateDirections)
{
    // candidateDirections() gives, without acos or atan2, the directions of the roots the
    // screen keeps: every candidate of screenedTurningPointCandidates() must lie within 1e-9 of
    // one of them, on arcs up to half a turn and on legs (pi (1 - 1e-9)), with the end's
    // direction given and not, for targets near and far, near double roots and on the arc's
    // own circle (where it may say it does not know).
    RandomGeometry random(53);
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    int candidates = 0, unknown = 0, fewer = 0;
    for (int i = 0; i < 20000; ++i)
    {
        Arc arc = random.arc(kPi);
        if (i % 3 == 0)
            arc.angle = kPi * (1.0 - 1e-9);
        Eigen::Vector3d target = arc.center + random.point(2.5 * arc.radius);
        if (i % 5 == 0)
            target = reachedFrom(arc, random.uniform(0.0, arc.angle), random.uniform(-kPi, kPi),
                                 random.uniform(0.0, kPi));
        if (i % 97 == 0)
            target = arc.pointAt(random.uniform(0.0, 2.0 * kPi));  // on the arc's own circle
        const double endCos = i % 2 == 0 ? std::cos(arc.angle) : kUnknown;
        const double endSin = i % 2 == 0 ? std::sin(arc.angle) : kUnknown;
        std::array<std::array<double, 2>, 2> directions{};
        const int count = detail::candidateDirections(arc, target, endCos, endSin, directions);
        std::array<double, 2> s{};
        const std::size_t found = detail::screenedTurningPointCandidates(arc, target, false, endCos, endSin, s);
        if (count < 0)
        {
            ++unknown;
            continue;
        }
        fewer += count < 2 ? 1 : 0;
        for (std::size_t k = 0; k < found; ++k)
        {
            ++candidates;
            double nearest = std::numeric_limits<double>::infinity();
            for (int d = 0; d < count; ++d)
                nearest = std::min(nearest, std::hypot(directions[std::size_t(d)][0] - std::cos(s[k]),
                                                       directions[std::size_t(d)][1] - std::sin(s[k])));
            EXPECT_LT(nearest, 1e-9) << "case " << i << ", s " << s[k];
        }
    }
    EXPECT_GT(candidates, 5000);
    EXPECT_GT(fewer, 2000);  // the screen's verdicts on single roots are given too
    EXPECT_GT(unknown, 0);
}

TEST(TurningPoints, CircleRootsGiveEveryCutOfTheArcItsScreenedCandidatesBitForBit)
{
    // A search keeps screenedCircleRoots() of an arc and asks candidatesOn() for the same arc
    // cut shorter (the channel, cut where a later arc leaves it): the roots of the whole arc must
    // serve every cut, each answer screenedTurningPointCandidates() of the cut arc itself, the
    // same doubles, with and without the filter and the end's direction, for cuts at random, at
    // each root and within round-off of it, at 0 and beyond half a turn; for targets near the
    // tori, on the arc's own circle and on its axis. The roots are asked again after their acos
    // and atan2 are kept. (Whether the candidates themselves are right is the tests' above.)
    RandomGeometry random(61);
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    int found = 0, cutOff = 0, onCircle = 0;
    for (int i = 0; i < 4000; ++i)
    {
        const Arc arc = random.arc(2.0 * kPi);
        Eigen::Vector3d target = arc.center + random.point(2.5 * arc.radius);
        if (i % 3 == 0)
            target = reachedFrom(arc, random.uniform(0.0, arc.angle), random.uniform(-kPi, kPi),
                                 random.uniform(0.0, kPi));
        if (i % 41 == 0)
            target = arc.pointAt(random.uniform(0.0, 2.0 * kPi));
        if (i % 43 == 0)
            target = arc.center + random.uniform(-2.0, 2.0) * arc.radius * arc.e1.cross(arc.e2);
        const bool filter = i % 2 == 0;
        detail::CircleRoots roots = detail::screenedCircleRoots(arc, target, filter);
        onCircle += roots.kind == detail::CircleRoots::Kind::everyPoint ? 1 : 0;
        std::array<double, 2> whole{};
        const std::size_t wholeCount = detail::turningPointCandidates(arc, target, whole);
        std::vector<double> cuts{arc.angle, 0.0, random.uniform(0.0, arc.angle), random.uniform(0.0, 0.5 * arc.angle)};
        for (std::size_t k = 0; k < wholeCount; ++k)
            for (double near : {0.0, 1e-13, -1e-13, 5e-13, -5e-13, 2e-12})
                if (whole[k] + near >= 0.0)
                    cuts.push_back(whole[k] + near);
        for (double cut : cuts)
            for (bool endGiven : {true, false})
            {
                Arc shorter = arc;
                shorter.angle = cut;
                const double endCos = endGiven ? std::cos(cut) : kUnknown;
                const double endSin = endGiven ? std::sin(cut) : kUnknown;
                std::array<double, 2> expected{}, got{};
                const std::size_t count =
                    detail::screenedTurningPointCandidates(shorter, target, filter, endCos, endSin, expected);
                ASSERT_EQ(detail::candidatesOn(roots, cut, endCos, endSin, got), count)
                    << "case " << i << ", cut " << cut;
                for (std::size_t k = 0; k < count; ++k)
                    EXPECT_EQ(std::memcmp(&expected[k], &got[k], sizeof(double)), 0) << "case " << i << ", cut " << cut;
                found += int(count);
                cutOff += count < wholeCount ? 1 : 0;
            }
    }
    EXPECT_GT(found, 10000);
    EXPECT_GT(cutOff, 1000);  // cuts that leave out roots the whole arc has
    EXPECT_GT(onCircle, 10);
}

TEST(TurningPoints, PossibleTurnsRuleOutOnlyPointsTheScreenFindsNothingFor)
{
    // markPossibleTurns() may mark a point impossible only where the screened closed form finds
    // no turning point and there is no forward one at all: checked on random arcs, with their
    // end's direction given and not, against points near and far from their tori, on the arc's
    // own circle (where the ends are reported) and on its axis.
    RandomGeometry random(43);
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    int ruledOut = 0, points = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Arc arc = random.arc(2.0 * kPi);
        detail::PointColumns columns;
        std::vector<Eigen::Vector3d> targets;
        for (int j = 0; j < 12; ++j)
        {
            Eigen::Vector3d p = arc.center + random.point(3.0 * arc.radius);
            if (j == 0)
                p = arc.pointAt(random.uniform(0.0, 2.0 * kPi));  // on the arc's own circle
            if (j == 1)
                p = arc.center + random.uniform(-2.0, 2.0) * arc.radius * arc.e1.cross(arc.e2);  // on its axis
            if (j == 2)
                p = reachedFrom(arc, random.uniform(0.0, arc.angle), random.uniform(-kPi, kPi),
                                random.uniform(0.0, kPi));
            targets.push_back(p);
            columns.x.push_back(p.x());
            columns.y.push_back(p.y());
            columns.z.push_back(p.z());
        }
        const bool endGiven = i % 2 == 0;
        const double endCos = endGiven ? std::cos(arc.angle) : kUnknown;
        const double endSin = endGiven ? std::sin(arc.angle) : kUnknown;
        std::vector<std::uint64_t> possible;
        detail::markPossibleTurns(arc, endCos, endSin, columns, possible);
        ASSERT_EQ(possible.size(), targets.size());
        for (std::size_t j = 0; j < targets.size(); ++j)
        {
            ++points;
            if (possible[j] != 0)
                continue;
            ++ruledOut;
            std::array<double, 2> s{};
            EXPECT_EQ(detail::screenedTurningPointCandidates(arc, targets[j], false, endCos, endSin, s), 0u)
                << "case " << i << ", point " << j;
            for (const TurningPoint &tp : findTurningPoints(arc, targets[j]))
                EXPECT_TRUE(turnsBackward(tp)) << "case " << i << ", point " << j << ": a forward turn at s " << tp.s;
        }
    }
    EXPECT_GT(ruledOut, points / 3);  // it rules out a good share of them
}

TEST(TurningPoints, ATargetNearTheArcsCircleStillGivesItsShortNextArcExactly)
{
    // The target reached from a known turning point s0 by a next arc of only 1e-2 to 1e-4 of a
    // radian, so it lies near the arc's own circle: there the closed form's coefficients cancel
    // and its root was off by up to 1e-5 in s (residual 3e-9 R, above the search's 1e-10 R).
    RandomGeometry random(29);
    for (double next : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4})
        for (int trial = 0; trial < 400; ++trial)
        {
            Arc arc = random.arc(kPi);
            arc.angle = kPi;
            if (trial % 3 == 2)
                arc.center += 100.0 * arc.radius * random.unit();  // the round-off grows with it
            const double s0 = random.uniform(0.2, kPi - 0.2);
            double spin = random.uniform(0.3, kPi - 0.3);
            if (trial % 2 == 1)
                spin = -spin;
            const Eigen::Vector3d target = reachedFrom(arc, s0, spin, next);
            const TurningPoints found = findTurningPoints(arc, target);
            const TurningPoint *nearest = nullptr;
            for (const TurningPoint &tp : found)
                if (nearest == nullptr || std::abs(tp.s - s0) < std::abs(nearest->s - s0))
                    nearest = &tp;
            ASSERT_NE(nearest, nullptr) << next << " " << trial;
            // Where the target is that close, the coordinates' round-off (1e-14 R at 100 R from
            // the origin) moves the root by up to about 1e-9: it is where the target is reached.
            EXPECT_NEAR(nearest->s, s0, 1e-8) << next << " " << trial;
            EXPECT_NEAR(nearest->next.angle, next, 1e-8) << next << " " << trial;
            expectExecutable(arc, *nearest, target);
        }
}

TEST(TurningPoints, ConstructedCaseHasTwoTurningPoints)
{
    Arc arc;
    arc.radius = 1.5;
    arc.center = Eigen::Vector3d(0.2, -0.1, 0.4);
    arc.e1 = Eigen::Vector3d(1, 1, 0).normalized();
    arc.e2 = Eigen::Vector3d(0, 0, 1);
    arc.angle = 2.0 * kPi - 1e-3;
    const Eigen::Vector3d target = reachedFrom(arc, 1.0, 0.7, 1.2);
    const TurningPoints found = findTurningPoints(arc, target);
    ASSERT_EQ(found.count, 2u);
    EXPECT_NEAR(found.points[0].s, 1.0, 1e-12);
    EXPECT_NEAR(found.points[0].next.angle, 1.2, 1e-12);
    EXPECT_NEAR(found.points[0].spin, 0.7, 1e-12);
    EXPECT_GT(found.points[1].s, found.points[0].s);
    EXPECT_GT(found.points[1].next.angle, kPi);  // the other root needs a forward angle beyond pi
    for (const TurningPoint &tp : found)
        expectExecutable(arc, tp, target);
    const std::vector<double> reference = scratchRoots(arc, target);
    ASSERT_EQ(reference.size(), 2u);
    EXPECT_NEAR(reference[0], 1.0, 1e-9);
    EXPECT_NEAR(reference[1], found.points[1].s, 1e-7);
}

TEST(TurningPoints, SignedSpinsAndForwardAnglesBeyondHalfATurn)
{
    RandomGeometry random(21);
    for (int i = 0; i < 500; ++i)
    {
        const Arc arc = random.arc(kPi);
        const double s = random.uniform(0.0, arc.angle), spin = random.uniform(-kPi + 1e-6, kPi);
        // Near 0 or 2 pi the target nears the heading line, where the spin is ill-conditioned.
        const double angle = random.uniform(0.1, 2.0 * kPi - 0.1);
        const Eigen::Vector3d target = reachedFrom(arc, s, spin, angle);
        bool recovered = false;
        for (const TurningPoint &tp : findTurningPoints(arc, target))
            if (std::abs(tp.s - s) < 1e-8)
            {
                recovered = true;
                EXPECT_NEAR(wrapToPi(tp.spin - spin), 0.0, 1e-7) << "case " << i;
                EXPECT_NEAR(tp.next.angle, angle, 1e-7) << "case " << i;
                expectExecutable(arc, tp, target);
            }
        EXPECT_TRUE(recovered) << "case " << i;
    }
}

// Arc planes where the paper's Eq. (1) frame vanishes or Eq. (4) divides by zero.
TEST(TurningPoints, DegenerateOrientationsOfThePaperStayExact)
{
    const Eigen::Vector3d normals[] = {{1, 0, 1}, {1, 0, -1}, {-1, 0, 1}, {1, 1, 1}, {1, -1, 1},
                                       {-1, 2, 1}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
    for (const Eigen::Vector3d &raw : normals)
    {
        const Eigen::Vector3d n = raw.normalized();
        Arc arc;
        arc.radius = 1.5;
        arc.e1 = n.unitOrthogonal();
        arc.e2 = n.cross(arc.e1);
        arc.angle = 1.8;
        ASSERT_LT((arc.normal() - n).norm(), 1e-15);
        const Eigen::Vector3d target = reachedFrom(arc, 0.4, 1.0, 0.9);
        const TurningPoints found = findTurningPoints(arc, target);
        bool recovered = false;
        for (const TurningPoint &tp : found)
        {
            ASSERT_TRUE(tp.next.center.allFinite() && std::isfinite(tp.spin) && std::isfinite(tp.next.angle));
            expectExecutable(arc, tp, target);
            recovered = recovered || (std::abs(tp.s - 0.4) < 1e-10 && std::abs(tp.next.angle - 0.9) < 1e-10 &&
                                      std::abs(tp.spin - 1.0) < 1e-10);
        }
        EXPECT_TRUE(recovered) << "normal " << raw.transpose();
    }
}

TEST(TurningPoints, TargetOnTheArcsOwnCircleReportsOnlyTheEnds)
{
    Arc arc;
    arc.radius = 1.0;
    arc.angle = 1.0;
    const Eigen::Vector3d ahead = arc.pointAt(2.0);  // further along the same circle
    const TurningPoints found = findTurningPoints(arc, ahead);
    ASSERT_EQ(found.count, 2u);
    EXPECT_EQ(found.points[0].s, 0.0);
    EXPECT_EQ(found.points[1].s, 1.0);
    EXPECT_NEAR(found.points[1].next.angle, 1.0, 1e-12);
    EXPECT_NEAR(found.points[1].spin, 0.0, 1e-12);
    for (const TurningPoint &tp : found)
        expectExecutable(arc, tp, ahead);
}

TEST(TurningPoints, UnreachableTargetHasNone)
{
    Arc arc;
    arc.radius = 1.0;
    arc.angle = 1.0;
    EXPECT_EQ(findTurningPoints(arc, Eigen::Vector3d(10, 0, 0)).count, 0u);
    EXPECT_EQ(findTurningPoints(arc, Eigen::Vector3d(0, 0, 5)).count, 0u);
    EXPECT_EQ(findTurningPoints(arc, Eigen::Vector3d(0, 0, 0)).count, 0u);  // the centre: g = R > 0
}
