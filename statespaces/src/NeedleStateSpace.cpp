#include "needleplan/statespaces/NeedleStateSpace.h"

#include "needleplan/Limits.h"

#include <ompl/base/StateSampler.h>
#include <ompl/util/Exception.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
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

        /** Samples poses uniformly (as SE(3) does) and leaves the sample with no target reached. */
        class NeedleStateSampler : public ob::StateSampler
        {
        public:
            NeedleStateSampler(const ob::StateSpace *space, ob::StateSamplerPtr poses)
              : ob::StateSampler(space), poses_(std::move(poses))
            {
            }
            void sampleUniform(ob::State *state) override
            {
                poses_->sampleUniform(state);
                NeedleStateSpace::setReached(state, 0);
            }
            void sampleUniformNear(ob::State *state, const ob::State *near, double distance) override
            {
                poses_->sampleUniformNear(state, near, distance);
                NeedleStateSpace::setReached(state, 0);
            }
            void sampleGaussian(ob::State *state, const ob::State *mean, double stdDev) override
            {
                poses_->sampleGaussian(state, mean, stdDev);
                NeedleStateSpace::setReached(state, 0);
            }

        private:
            ob::StateSamplerPtr poses_;
        };
    }  // namespace

    NeedleStateSpace::NeedleStateSpace(double radius, bool dutyCycled) : radius_(1.0), dutyCycled_(dutyCycled)
    {
        setName("Needle" + getName());
        setRadius(radius);
        // setParam() takes a refusal as std::invalid_argument (it then returns false).
        params().declareParam<double>(
            "radius",
            [this](double r) {
                try
                {
                    setRadius(r);
                }
                catch (const ompl::Exception &e)
                {
                    throw std::invalid_argument(e.what());
                }
            },
            [this] { return radius_; });
        params().declareParam<bool>(
            "duty_cycled", [this](bool d) { setDutyCycled(d); }, [this] { return dutyCycled_; });
    }

    void NeedleStateSpace::setRadius(double radius)
    {
        if (!(radius >= limit::kMinRadius && radius <= limit::kMaxMagnitude))
        {
            std::ostringstream message;
            message << "NeedleStateSpace: the radius must be between " << limit::kMinRadius << " and "
                    << limit::kMaxMagnitude << ", not " << radius;
            throw ompl::Exception(message.str());
        }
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

    void NeedleStateSpace::setTargets(std::vector<Eigen::Vector3d> targets, double tolerance)
    {
        if (targets.size() > kMaxTargets)
            throw ompl::Exception("NeedleStateSpace: at most " + std::to_string(kMaxTargets) + " targets are recorded");
        for (const Eigen::Vector3d &target : targets)
            if (!target.allFinite())
                throw ompl::Exception("NeedleStateSpace: every target coordinate must be finite");
        if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
            throw ompl::Exception("NeedleStateSpace: the target tolerance must be a finite number >= 0");
        targets_ = std::move(targets);
        targetTolerance_ = std::max(tolerance, getReachTolerance());
    }

    std::uint32_t NeedleStateSpace::targetsAt(const Eigen::Vector3d &position) const
    {
        std::uint32_t mask = 0;
        for (std::size_t i = 0; i < targets_.size(); ++i)
            if ((targets_[i] - position).norm() <= targetTolerance_)
                mask |= std::uint32_t(1) << i;
        return mask;
    }

    std::uint32_t NeedleStateSpace::allTargets() const
    {
        return targets_.size() >= 32 ? ~std::uint32_t(0) : (std::uint32_t(1) << targets_.size()) - 1;
    }

    std::uint32_t NeedleStateSpace::getReached(const ob::State *state)
    {
        return state->as<StateType>()->reached;
    }

    void NeedleStateSpace::setReached(ob::State *state, std::uint32_t reached)
    {
        state->as<StateType>()->reached = reached;
    }

    std::uint32_t NeedleStateSpace::reachedAfter(const ob::State *from, const ob::State *to) const
    {
        return getReached(from) | targetsAt(positionOf(to));
    }

    TipMotion NeedleStateSpace::motion(const ob::State *from, const ob::State *to) const
    {
        return tipMotion(getTipFrame(from), getTipFrame(to), radius_, dutyCycled_, getReachTolerance());
    }

    double NeedleStateSpace::distance(const ob::State *state1, const ob::State *state2) const
    {
        const TipMotion needle = motion(state1, state2);
        if (needle.kind != TipMotion::Kind::None)
            return needle.insertedLength();
        const TipFrame from = getTipFrame(state1);
        const TipFrame to = getTipFrame(state2);
        const PointSteering &steering = needle.steering;
        const Eigen::Vector3d arrival = steering.frameAt(from, 1.0).heading();
        // The heading error as the length of a radius-R arc that would turn it away.
        const double headingError = std::atan2(arrival.cross(to.heading()).norm(), arrival.dot(to.heading()));
        return steering.length + steering.miss + radius_ * headingError;
    }

    void NeedleStateSpace::interpolate(const ob::State *from, const ob::State *to, double t, ob::State *state) const
    {
        // t = 0 must return from exactly (OMPL copies it).
        if (t <= 0.0)
        {
            copyState(state, from);
            return;
        }
        const TipFrame start = getTipFrame(from);
        const TipMotion needle = motion(from, to);
        const std::uint32_t reached = getReached(from);
        setTipFrame(state, needle.frameAt(start, getTipFrame(to), t));
        setReached(state, reached | targetsAt(positionOf(state)));
    }

    void NeedleStateSpace::interpolate(const ob::State *from, const PointSteering &steering, double t,
                                       ob::State *state) const
    {
        if (t <= 0.0)
        {
            copyState(state, from);
            return;
        }
        const std::uint32_t reached = getReached(from);
        setTipFrame(state, steering.frameAt(getTipFrame(from), std::min(t, 1.0)));
        setReached(state, reached | targetsAt(positionOf(state)));
    }

    ob::State *NeedleStateSpace::allocState() const
    {
        auto *state = new StateType();
        allocStateComponents(state);
        return state;
    }

    void NeedleStateSpace::freeState(ob::State *state) const
    {
        auto *needle = static_cast<StateType *>(state);
        for (unsigned i = 0; i < componentCount_; ++i)
            components_[i]->freeState(needle->components[i]);
        delete[] needle->components;
        delete needle;
    }

    void NeedleStateSpace::copyState(ob::State *destination, const ob::State *source) const
    {
        SE3StateSpace::copyState(destination, source);
        setReached(destination, getReached(source));
    }

    bool NeedleStateSpace::equalStates(const ob::State *state1, const ob::State *state2) const
    {
        return SE3StateSpace::equalStates(state1, state2) && getReached(state1) == getReached(state2);
    }

    unsigned int NeedleStateSpace::getSerializationLength() const
    {
        return SE3StateSpace::getSerializationLength() + unsigned(sizeof(std::uint32_t));
    }

    void NeedleStateSpace::serialize(void *serialization, const ob::State *state) const
    {
        SE3StateSpace::serialize(serialization, state);
        const std::uint32_t reached = getReached(state);
        std::memcpy(static_cast<char *>(serialization) + SE3StateSpace::getSerializationLength(), &reached,
                    sizeof reached);
    }

    void NeedleStateSpace::deserialize(ob::State *state, const void *serialization) const
    {
        SE3StateSpace::deserialize(state, serialization);
        std::uint32_t reached = 0;
        std::memcpy(&reached, static_cast<const char *>(serialization) + SE3StateSpace::getSerializationLength(),
                    sizeof reached);
        setReached(state, reached);
    }

    void NeedleStateSpace::printState(const ob::State *state, std::ostream &out) const
    {
        SE3StateSpace::printState(state, out);
        out << "targets reached (bit mask): " << getReached(state) << std::endl;
    }

    ob::StateSamplerPtr NeedleStateSpace::allocDefaultStateSampler() const
    {
        return std::make_shared<NeedleStateSampler>(this, SE3StateSpace::allocDefaultStateSampler());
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
