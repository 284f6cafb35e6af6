#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/util/Exception.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace needleplan
{
    namespace ob = ompl::base;

    namespace
    {
        Eigen::Vector3d positionOf(const ob::State *state)
        {
            const auto *s = state->as<ob::SE3StateSpace::StateType>();
            return {s->getX(), s->getY(), s->getZ()};
        }
    }  // namespace

    NeedleStateSpace::NeedleStateSpace(double radius, bool dutyCycled) : radius_(1.0), dutyCycled_(dutyCycled)
    {
        setName("Needle" + getName());
        setRadius(radius);
        params().declareParam<double>(
            "radius", [this](double r) { setRadius(r); }, [this] { return radius_; });
        params().declareParam<bool>(
            "duty_cycled", [this](bool d) { setDutyCycled(d); }, [this] { return dutyCycled_; });
    }

    void NeedleStateSpace::setRadius(double radius)
    {
        if (!(radius > 0.0) || !std::isfinite(radius))
            throw ompl::Exception("NeedleStateSpace: the radius must be a finite number > 0, not " +
                                  std::to_string(radius));
        radius_ = radius;
    }

    TipFrame NeedleStateSpace::getTipFrame(const ob::State *state)
    {
        const ob::SO3StateSpace::StateType &r = state->as<ob::SE3StateSpace::StateType>()->rotation();
        const Eigen::Matrix3d m = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
        return TipFrame(positionOf(state), m.col(2), m.col(0));
    }

    void NeedleStateSpace::setTipFrame(ob::State *state, const TipFrame &frame)
    {
        Eigen::Matrix3d m;
        m.col(0) = frame.bevel();
        m.col(1) = frame.heading().cross(frame.bevel());
        m.col(2) = frame.heading();
        const Eigen::Quaterniond q = Eigen::Quaterniond(m).normalized();
        auto *s = state->as<ob::SE3StateSpace::StateType>();
        s->setXYZ(frame.position().x(), frame.position().y(), frame.position().z());
        s->rotation().x = q.x();
        s->rotation().y = q.y();
        s->rotation().z = q.z();
        s->rotation().w = q.w();
    }

    PointSteering NeedleStateSpace::steer(const ob::State *from, const ob::State *to) const
    {
        return steerTowards(getTipFrame(from), positionOf(to), radius_, dutyCycled_);
    }

    bool NeedleStateSpace::reaches(const ob::State *from, const ob::State *to) const
    {
        return steer(from, to).reaches(getReachTolerance());
    }

    double NeedleStateSpace::distance(const ob::State *state1, const ob::State *state2) const
    {
        const TipFrame from = getTipFrame(state1);
        const TipFrame to = getTipFrame(state2);
        const PointSteering steering = steerTowards(from, to.position(), radius_, dutyCycled_);
        const Eigen::Vector3d arrival = steering.frameAt(from, 1.0).heading();
        // The heading error as the length of a radius-R arc that would turn it away.
        const double headingError = std::atan2(arrival.cross(to.heading()).norm(), arrival.dot(to.heading()));
        return steering.length + steering.miss + radius_ * headingError;
    }

    void NeedleStateSpace::interpolate(const ob::State *from, const ob::State *to, double t, ob::State *state) const
    {
        interpolate(from, steer(from, to), t, state);
    }

    void NeedleStateSpace::interpolate(const ob::State *from, const PointSteering &steering, double t,
                                       ob::State *state) const
    {
        // t = 0 must return from exactly (OMPL copies it), so the spin only acts once the tip moves on.
        if (t <= 0.0)
        {
            copyState(state, from);
            return;
        }
        setTipFrame(state, steering.frameAt(getTipFrame(from), std::min(t, 1.0)));
    }

    void NeedleStateSpace::sanityChecks() const
    {
        const double zero = std::numeric_limits<double>::epsilon();
        const double eps = std::numeric_limits<float>::epsilon();
        // Disabled, because they cannot hold for a needle:
        // - symmetry: the needle only moves forward, so a -> b and b -> a are different arcs;
        // - triangle inequality: the connection to a point it cannot reach is charged its miss,
        //   which is not additive along a path;
        // - distance bound: an arc (a loop of up to 2 pi R) is longer than the SE(3) extent;
        // - interpolation: interpolate(a, b, 1) ends at b's position only when b is reachable
        //   (for a fixed radius a measure-zero set) and never takes b's orientation.
        // The tests check these properties where they do hold (reachable points).
        const unsigned flags = ~(STATESPACE_DISTANCE_SYMMETRIC | STATESPACE_TRIANGLE_INEQUALITY |
                                 STATESPACE_DISTANCE_BOUND | STATESPACE_INTERPOLATION);
        StateSpace::sanityChecks(zero, eps, flags);
    }
}  // namespace needleplan
