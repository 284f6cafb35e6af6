#include "needleplan/planners/MultiTargetInsertionPlanner.h"

#include "CountParameter.h"

#include "needleplan/geometry/CsPath.h"
#include "needleplan/plan/PlanSampling.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/search/Refinement.h"
#include "needleplan/planners/SpaceInformationArcValidator.h"
#include "needleplan/planners/TissueDamageObjective.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/search/MultiTargetSearch.h"
#include "needleplan/search/PortSweep.h"
#include "needleplan/statespaces/NeedleStateSpace.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace needleplan
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;

    namespace
    {
        constexpr double kInfinity = std::numeric_limits<double>::infinity();

        /** Every digit, so a benchmark database holds the damage the plan has. */
        std::string fullPrecision(double value)
        {
            std::ostringstream out;
            out << std::setprecision(17) << value;
            return out.str();
        }

        Eigen::Vector3d positionOf(const ob::State *state)
        {
            const auto *s = state->as<ob::SE3StateSpace::StateType>();
            return {s->getX(), s->getY(), s->getZ()};
        }

        /** Refuses \e value of parameter \e name outside [\e lo, \e hi] the way OMPL's
            setParam() takes a refusal: as std::invalid_argument, so that setParam() returns false
            and the parameter keeps its value (OMPL reads "-1" for an unsigned as 4294967295). */
        void requireWithin(const char *name, unsigned value, long long lo, long long hi)
        {
            if ((long long)value < lo || (long long)value > hi)
                throw std::invalid_argument(std::string("MultiTargetInsertion: ") + name + " must be between " +
                                            std::to_string(lo) + " and " + std::to_string(hi) + ", not " +
                                            std::to_string(value));
        }

        /** validatePorts(), its error as setParam() takes a refusal (std::invalid_argument). */
        void requireValidPorts(const PortGrid &ports)
        {
            try
            {
                validatePorts(ports);
            }
            catch (const ProblemError &e)
            {
                throw std::invalid_argument(std::string("MultiTargetInsertion: the port region: ") + e.what());
            }
        }

        /** The targets of a goal the planner understands (a MultiTargetGoal), or nothing. A
            GoalState is not one: it asks for an orientation at the end, which the needle's last
            arc fixes, and a GoalStates asks for any one of its states, not all. */
        std::optional<std::vector<Eigen::Vector3d>> targetsOf(const ob::Goal *goal)
        {
            if (const auto *multi = dynamic_cast<const MultiTargetGoal *>(goal))
                return multi->getTargets();
            return std::nullopt;
        }

        /** The first of \e points outside the position bounds of \e space, if any. */
        std::optional<std::size_t> outsideBounds(const ob::SE3StateSpace &space,
                                                 const std::vector<Eigen::Vector3d> &points)
        {
            const ob::RealVectorBounds &bounds = space.getBounds();
            for (std::size_t i = 0; i < points.size(); ++i)
                for (int k = 0; k < 3; ++k)
                    if (!(points[i][k] >= bounds.low[std::size_t(k)] && points[i][k] <= bounds.high[std::size_t(k)]))
                        return i;
            return std::nullopt;
        }

    }  // namespace

    MultiTargetInsertionPlanner::MultiTargetInsertionPlanner(const ob::SpaceInformationPtr &si)
      : ob::Planner(si, "MultiTargetInsertion"), plan_(Plan::infeasible("not solved yet")), bestDamage_(kInfinity),
        bestCost_(kInfinity)
    {
        // Every plan it returns reaches every target; it optimises the damage over the ports
        // with worker threads.
        specs_.approximateSolutions = false;
        specs_.optimizingPaths = true;
        specs_.multithreaded = true;
        specs_.directed = true;
        declareCount("rotation_samples", &MultiTargetInsertionPlanner::setRotationSamples,
                     &MultiTargetInsertionPlanner::getRotationSamples, 1, limit::kMaxRotationSamples);
        declareParam<bool>("reachability_filter", this, &MultiTargetInsertionPlanner::setReachabilityFilter,
                           &MultiTargetInsertionPlanner::getReachabilityFilter, "0,1");
        declareParam<bool>("tree_of_arcs", this, &MultiTargetInsertionPlanner::setTreeOfArcs,
                           &MultiTargetInsertionPlanner::getTreeOfArcs, "0,1");
        declareParam<std::string>("steering", this, &MultiTargetInsertionPlanner::setSteering,
                                  &MultiTargetInsertionPlanner::getSteering, "constant_curvature,bounded_curvature");
        declareParam<std::string>("order_search", this, &MultiTargetInsertionPlanner::setOrderSearch,
                                  &MultiTargetInsertionPlanner::getOrderSearch,
                                  "auto,exhaustive,branch_and_bound,beam");
        declareCount("beam_width", &MultiTargetInsertionPlanner::setBeamWidth,
                     &MultiTargetInsertionPlanner::getBeamWidth, 1, limit::kMaxBeamWidth);
        declareCount("threads", &MultiTargetInsertionPlanner::setThreads, &MultiTargetInsertionPlanner::getThreads, 0,
                     limit::kMaxThreads);
        declareCount("intermediate_turns", &MultiTargetInsertionPlanner::setIntermediateTurns,
                     &MultiTargetInsertionPlanner::getIntermediateTurns, 0, limit::kMaxIntermediateTurns);
        declareCount("intermediate_rotations", &MultiTargetInsertionPlanner::setIntermediateRotations,
                     &MultiTargetInsertionPlanner::getIntermediateRotations, 1, limit::kMaxIntermediateRotations);
        declareParam<bool>("refine", this, &MultiTargetInsertionPlanner::setRefine,
                           &MultiTargetInsertionPlanner::getRefine, "0,1");
        declareCount("port_grid_x", &MultiTargetInsertionPlanner::setPortGridX,
                     &MultiTargetInsertionPlanner::getPortGridX, 1, (long long)limit::kMaxPorts);
        declareCount("port_grid_y", &MultiTargetInsertionPlanner::setPortGridY,
                     &MultiTargetInsertionPlanner::getPortGridY, 1, (long long)limit::kMaxPorts);
        addPlannerProgressProperty("best tissue damage REAL", [this] { return fullPrecision(getBestDamage()); });
        addPlannerProgressProperty("best cost REAL", [this] { return fullPrecision(getBestCost()); });
        addPlannerProgressProperty("ports searched INTEGER",
                                   [this] { return std::to_string(getPortsSearched()); });
        addPlannerProgressProperty("ports INTEGER", [this] { return std::to_string(getPortCount()); });
    }

    void MultiTargetInsertionPlanner::declareCount(const std::string &name,
                                                   void (MultiTargetInsertionPlanner::*set)(unsigned),
                                                   unsigned (MultiTargetInsertionPlanner::*get)() const, long long lo,
                                                   long long hi)
    {
        detail::declareCountParameter(
            params(), getName(), name, [this, set](unsigned value) { (this->*set)(value); },
            [this, get] { return (this->*get)(); }, lo, hi);
    }

    MultiTargetInsertionPlanner::~MultiTargetInsertionPlanner()
    {
        freeTreeStates();
    }

    void MultiTargetInsertionPlanner::setup()
    {
        ob::Planner::setup();
        if (dynamic_cast<const NeedleStateSpace *>(si_->getStateSpace().get()) == nullptr)
            throw ompl::Exception(getName(), "the state space must be a needleplan::NeedleStateSpace");
        // OMPL's default motion validator checks straight motions; the needle's are arcs,
        // spins and retractions, and only ArcMotionValidator keeps the targets on a path.
        if (dynamic_cast<const ob::DiscreteMotionValidator *>(si_->getMotionValidator().get()) != nullptr)
        {
            OMPL_INFORM("%s: installing an ArcMotionValidator for the needle's motions", getName().c_str());
            si_->setMotionValidator(std::make_shared<ArcMotionValidator>(si_));
            si_->setup();
        }
        if (pdef_ && !pdef_->hasOptimizationObjective())
            pdef_->setOptimizationObjective(std::make_shared<TissueDamageObjective>(si_));
    }

    void MultiTargetInsertionPlanner::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
    {
        ob::Planner::setProblemDefinition(pdef);
        // Installed here already, so that a SimpleSetup's path simplifier gets it too.
        if (pdef_ && !pdef_->hasOptimizationObjective())
            pdef_->setOptimizationObjective(std::make_shared<TissueDamageObjective>(si_));
        resetSearch();
    }

    void MultiTargetInsertionPlanner::clear()
    {
        ob::Planner::clear();
        resetSearch();
    }

    void MultiTargetInsertionPlanner::resetSearch()
    {
        sweep_.reset();
        search_.reset();
        validator_.reset();
        chain_.reset();
        refined_.reset();
        plan_ = Plan::infeasible("not solved yet");
        bestDamage_ = kInfinity;
        bestCost_ = kInfinity;
        portsSearched_ = 0;
        portCount_ = 0;
        searchedTargets_.clear();
        searchedPorts_.clear();
        freeTreeStates();
    }

    void MultiTargetInsertionPlanner::setPortRegion(const PortGrid &ports)
    {
        requireValidPorts(ports);
        portRegion_ = ports;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::clearPortRegion()
    {
        portRegion_.reset();
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setRotationSamples(unsigned samples)
    {
        requireWithin("rotation_samples", samples, 1, limit::kMaxRotationSamples);
        settings_.rotationSamples = samples;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setReachabilityFilter(bool on)
    {
        settings_.reachabilityFilter = on;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setTreeOfArcs(bool on)
    {
        settings_.treeOfArcs = on;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setSteering(const std::string &name)
    {
        const std::optional<Steering> steering = steeringFromName(name);
        if (!steering)
            throw std::invalid_argument("MultiTargetInsertion: steering must be constant_curvature or "
                                        "bounded_curvature, not '" +
                                        name + "'");
        settings_.steering = *steering;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setOrderSearch(const std::string &name)
    {
        if (name == "auto")
            orderSearch_.reset();
        else if (name == orderSearchName(OrderSearch::Exhaustive))
            orderSearch_ = OrderSearch::Exhaustive;
        else if (name == orderSearchName(OrderSearch::BranchAndBound))
            orderSearch_ = OrderSearch::BranchAndBound;
        else if (name == orderSearchName(OrderSearch::Beam))
            orderSearch_ = OrderSearch::Beam;
        else
            throw std::invalid_argument("MultiTargetInsertion: order_search must be auto, exhaustive, "
                                        "branch_and_bound or beam, not '" +
                                        name + "'");
        resetSearch();
    }

    std::string MultiTargetInsertionPlanner::getOrderSearch() const
    {
        return orderSearch_ ? orderSearchName(*orderSearch_) : "auto";
    }

    void MultiTargetInsertionPlanner::setBeamWidth(unsigned width)
    {
        requireWithin("beam_width", width, 1, limit::kMaxBeamWidth);
        settings_.beamWidth = width;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setIntermediateTurns(unsigned turns)
    {
        requireWithin("intermediate_turns", turns, 0, limit::kMaxIntermediateTurns);
        settings_.maxIntermediateTurns = turns;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setIntermediateRotations(unsigned rotations)
    {
        requireWithin("intermediate_rotations", rotations, 1, limit::kMaxIntermediateRotations);
        settings_.intermediateRotations = rotations;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setRefine(bool on)
    {
        refine_ = on;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setSearchSettings(const SearchSettings &settings)
    {
        const unsigned threads = settings_.threads;
        settings_ = settings;
        settings_.threads = threads;  // a planner parameter of its own
        settings_.progress = nullptr;
        orderSearch_ = settings.orderSearch;
        resetSearch();
    }

    void MultiTargetInsertionPlanner::setThreads(unsigned threads)
    {
        requireWithin("threads", threads, 0, limit::kMaxThreads);
        settings_.threads = threads;
    }

    void MultiTargetInsertionPlanner::setPortGridX(unsigned nx)
    {
        setPortCount("port_grid_x", &PortGrid::nx, gridX_, nx);
    }

    void MultiTargetInsertionPlanner::setPortGridY(unsigned ny)
    {
        setPortCount("port_grid_y", &PortGrid::ny, gridY_, ny);
    }

    void MultiTargetInsertionPlanner::setPortCount(const char *name, std::size_t PortGrid::*count, std::size_t &kept,
                                                   unsigned value)
    {
        requireWithin(name, value, 1, (long long)limit::kMaxPorts);
        if (portRegion_)
        {
            PortGrid region = *portRegion_;
            region.*count = value;
            requireValidPorts(region);
            portRegion_ = region;
        }
        kept = value;
        resetSearch();
    }

    unsigned MultiTargetInsertionPlanner::getPortGridX() const
    {
        return unsigned(portRegion_ ? portRegion_->nx : gridX_);
    }

    unsigned MultiTargetInsertionPlanner::getPortGridY() const
    {
        return unsigned(portRegion_ ? portRegion_->ny : gridY_);
    }

    std::vector<Eigen::Vector3d> MultiTargetInsertionPlanner::candidatePorts() const
    {
        std::vector<Eigen::Vector3d> ports;
        if (portRegion_)
            for (std::size_t p = 0; p < portRegion_->size(); ++p)
                ports.push_back(portRegion_->port(p));
        else
            for (unsigned i = 0; i < pdef_->getStartStateCount(); ++i)
                ports.push_back(positionOf(pdef_->getStartState(i)));
        return ports;
    }

    bool MultiTargetInsertionPlanner::problemChanged() const
    {
        // A goal made later on the same space renumbers the targets the states record.
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        const std::optional<std::vector<Eigen::Vector3d>> targets = targetsOf(pdef_->getGoal().get());
        return !targets || *targets != searchedTargets_ || space.getTargets() != searchedTargets_ ||
               candidatePorts() != searchedPorts_;
    }

    bool MultiTargetInsertionPlanner::thresholdMet() const
    {
        // Under another objective a plan's cost is known only from its path: the search, which
        // minimises the damage, then runs on.
        const ob::OptimizationObjectivePtr &objective = pdef_->getOptimizationObjective();
        const double best = bestDamage_.load();
        return objective && costIsDamage_ && std::isfinite(best) && objective->isSatisfied(ob::Cost(best));
    }

    bool MultiTargetInsertionPlanner::prepare(ob::PlannerStatus &failure)
    {
        auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        const std::optional<std::vector<Eigen::Vector3d>> targets = targetsOf(pdef_->getGoal().get());
        if (!targets)
        {
            OMPL_ERROR("%s: the goal must be a MultiTargetGoal (a GoalState's orientation is not one the needle can "
                       "choose, and a GoalStates is met by any one of its states)",
                       getName().c_str());
            failure = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
            return false;
        }
        try
        {
            validateTargets(*targets, space.getRadius(), orderSearch_);
        }
        catch (const ProblemError &e)
        {
            OMPL_ERROR("%s: the goal's targets: %s", getName().c_str(), e.what());
            failure = ob::PlannerStatus::INVALID_GOAL;
            return false;
        }
        if (settings_.steering == Steering::BoundedCurvature && !space.isDutyCycled())
        {
            // Its straight pieces would not be motions of the space (ArcMotionValidator, distance()).
            OMPL_ERROR("%s: steering bounded_curvature needs a duty-cycled NeedleStateSpace", getName().c_str());
            failure = ob::PlannerStatus::ABORT;
            return false;
        }
        if (settings_.steering == Steering::BoundedCurvature && settings_.maxIntermediateTurns > 0)
        {
            OMPL_ERROR("%s: intermediate turns need steering constant_curvature", getName().c_str());
            failure = ob::PlannerStatus::ABORT;
            return false;
        }
        std::vector<Eigen::Vector3d> ports = candidatePorts();
        const double skinZ = portRegion_ ? portRegion_->z : -kInfinity;
        if (!validPlaces(space, *targets, ports, failure))
            return false;
        // The path's states record these targets (another goal on the space may have set others).
        if (space.getTargets() != *targets)
        {
            const auto *region = dynamic_cast<const ob::GoalRegion *>(pdef_->getGoal().get());
            space.setTargets(*targets, region != nullptr ? region->getThreshold() : 0.0);
        }
        SearchSettings settings = settings_;
        settings.orderSearch = orderSearchFor(targets->size(), orderSearch_, settings_.maxIntermediateTurns);
        settings.progress = nullptr;
        validator_ = std::make_unique<SpaceInformationArcValidator>(si_, skinZ);
        search_ = std::make_unique<MultiTargetSearch>(space.getRadius(), *targets, validator_.get(), settings);
        searchedTargets_ = *targets;
        searchedPorts_ = ports;
        portCount_ = ports.size();
        sweep_ = std::make_unique<PortSweep>(*search_, std::move(ports));
        return true;
    }

    bool MultiTargetInsertionPlanner::validPlaces(const NeedleStateSpace &space,
                                                  const std::vector<Eigen::Vector3d> &targets,
                                                  const std::vector<Eigen::Vector3d> &ports,
                                                  ob::PlannerStatus &failure) const
    {
        auto refuse = [&](ob::PlannerStatus status, const std::string &why) {
            OMPL_ERROR("%s: %s", getName().c_str(), why.c_str());
            failure = status;
            return false;
        };
        if (ports.empty())
            return refuse(ob::PlannerStatus::INVALID_START, "no candidate port: set a port region or add start states");
        const std::optional<std::size_t> start = portRegion_ ? std::nullopt : outsideBounds(space, ports);
        if (start)
            return refuse(ob::PlannerStatus::INVALID_START,
                          "start state " + std::to_string(*start + 1) + " lies outside the state space's bounds");
        if (const std::optional<std::size_t> outside = outsideBounds(space, targets))
            return refuse(ob::PlannerStatus::INVALID_GOAL,
                          "target " + std::to_string(*outside + 1) + " lies outside the state space's bounds");
        for (std::size_t i = 0; portRegion_ && i < targets.size(); ++i)
            if (!(targets[i].z() > portRegion_->z))
                return refuse(ob::PlannerStatus::INVALID_GOAL,
                              "target " + std::to_string(i + 1) + " lies on the skin side of the port plane");
        return true;
    }

    ob::PlannerStatus MultiTargetInsertionPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        if (!setup_)
            setup();
        if (!pdef_ || !pdef_->getGoal())
        {
            OMPL_ERROR("%s: no problem definition or no goal", getName().c_str());
            return ob::PlannerStatus::INVALID_GOAL;
        }
        if (!pdef_->hasOptimizationObjective())
            pdef_->setOptimizationObjective(std::make_shared<TissueDamageObjective>(si_));
        costIsDamage_ = dynamic_cast<const TissueDamageObjective *>(pdef_->getOptimizationObjective().get()) != nullptr;
        if (sweep_ && problemChanged())
            resetSearch();
        ob::PlannerStatus failure;
        if (!sweep_ && !prepare(failure))
            return failure;

        OMPL_INFORM("%s: searching %zu of %zu ports", getName().c_str(), sweep_->ports().size() - sweep_->searched(),
                    sweep_->ports().size());
        if (!thresholdMet())
            sweep_->advance(settings_.threads, [this, &ptc] { return ptc() || thresholdMet(); },
                            [this](std::size_t searched, std::size_t, double best) {
                                portsSearched_ = searched;
                                bestDamage_ = best;
                                if (costIsDamage_)
                                    bestCost_ = best;
                            });
        portsSearched_ = sweep_->searched();
        adoptBest();
        const bool complete = sweep_->complete();
        if (!chain_)
        {
            if (!complete)
                return ob::PlannerStatus::TIMEOUT;
            plan_ = Plan::infeasible("every candidate port was searched: no port, target order and first arc "
                                     "reaches every target along valid arcs.");
            OMPL_INFORM("%s: %s", getName().c_str(), plan_.reason.c_str());
            return ob::PlannerStatus::ABORT;
        }
        const ob::OptimizationObjectivePtr &objective = pdef_->getOptimizationObjective();
        const std::shared_ptr<og::PathGeometric> path = pathOf(plan_);
        const ob::Cost cost = costIsDamage_ ? ob::Cost(plan_.tissueDamage) : path->cost(objective);
        bestCost_ = cost.value();
        ob::PlannerSolution solution(path);
        solution.setPlannerName(getName());
        solution.setOptimized(objective, cost, objective->isSatisfied(cost));
        pdef_->addSolutionPath(solution);
        OMPL_INFORM("%s: tissue damage %.9g, optimised over %zu of %zu ports", getName().c_str(), plan_.tissueDamage,
                    sweep_->searched(), sweep_->ports().size());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }

    void MultiTargetInsertionPlanner::adoptBest()
    {
        chain_ = sweep_->best();
        if (!chain_)
            return;
        // Off the grid once every port is searched, as the CLI does (search.refine).
        if (refine_ && portRegion_ && sweep_->complete())
        {
            if (!refined_)
            {
                SearchedCells cells{sweep_->ports(), search_->orders(), sweep_->perOrder()};
                RefinementSettings refinement;
                refinement.threads = settings_.threads;
                refined_ = refineGridOptimum(*search_, *chain_, cells, *portRegion_, refinement).chain;
            }
            chain_ = refined_;
        }
        plan_ = Plan::fromChain(*chain_);
        bestDamage_ = chain_->damage();
        if (costIsDamage_)
            bestCost_ = bestDamage_.load();
        buildTree(*chain_);
    }

    std::shared_ptr<og::PathGeometric> MultiTargetInsertionPlanner::pathOf(const Plan &plan) const
    {
        // The plan's own motion (inserts, retractions past spins, spins in place) sampled by the
        // library no coarser than the space's longest valid segment; each state records the
        // targets reached so far, as NeedleStateSpace's motions do.
        const auto &space = *si_->getStateSpace()->as<NeedleStateSpace>();
        auto path = std::make_shared<og::PathGeometric>(si_);
        ob::State *state = si_->allocState();
        std::uint32_t reached = 0;
        for (const TipFrame &frame : sampleTipPath(plan, si_->getStateSpace()->getLongestValidSegmentLength()))
        {
            NeedleStateSpace::setTipFrame(state, frame);
            reached |= space.targetsAt(frame.position());
            NeedleStateSpace::setReached(state, reached);
            path->append(state);
        }
        si_->freeState(state);
        return path;
    }

    void MultiTargetInsertionPlanner::freeTreeStates()
    {
        for (ob::State *state : treeStates_)
            si_->freeState(state);
        treeStates_.clear();
        treeEdges_.clear();
        treeTargets_.clear();
    }

    void MultiTargetInsertionPlanner::buildTree(const InsertionChain &chain)
    {
        // Vertices: the port, each turning point (where the insertion branches), each target;
        // edges: the pieces of arc between them, weighted by their length.
        freeTreeStates();
        // Each state records the targets reached when the needle first gets there.
        std::uint32_t reached = 0;
        auto vertex = [this, &reached](const TipFrame &frame) {
            treeStates_.push_back(si_->allocState());
            NeedleStateSpace::setTipFrame(treeStates_.back(), frame);
            NeedleStateSpace::setReached(treeStates_.back(), reached);
            return treeStates_.size() - 1;
        };
        const std::size_t n = chain.arcs.size();
        std::vector<std::size_t> startVertex(n);
        startVertex[0] = vertex(chain.arcs[0].arc.frameAt(0.0));
        for (std::size_t k = 0; k < n; ++k)
        {
            // An insertion: its arc, then (bounded curvature) its straight piece.
            const CsPath arc{true, 0.0, chain.arcs[k].arc, chain.arcs[k].straight};
            const double radius = arc.arc.radius;
            // The arcs that start on this one, by where they start.
            std::vector<std::pair<double, std::size_t>> branches;
            for (std::size_t c = k + 1; c < n; ++c)
                if (chain.arcs[c].startsOn == int(k))
                    branches.emplace_back(chain.arcs[c].turnParam, c);
            std::sort(branches.begin(), branches.end());
            std::size_t from = startVertex[k];
            double at = 0.0;
            for (const auto &[s, child] : branches)
            {
                if (s > at)
                {
                    const std::size_t next = vertex(arc.frameAt(s));
                    treeEdges_.push_back({from, next, radius * (s - at)});
                    from = next;
                    at = s;
                }
                startVertex[child] = from;
            }
            if (chain.arcs[k].target >= 0)
                reached |= std::uint32_t(1) << unsigned(chain.arcs[k].target);
            const std::size_t end = vertex(arc.frameAt(arc.endParam()));
            treeEdges_.push_back({from, end, radius * (arc.endParam() - at)});
            if (chain.arcs[k].target >= 0)  // not an intermediate turn's end
                treeTargets_.push_back(end);
        }
    }

    void MultiTargetInsertionPlanner::getPlannerData(ob::PlannerData &data) const
    {
        ob::Planner::getPlannerData(data);
        if (treeStates_.empty())
            return;
        std::vector<unsigned> index(treeStates_.size());
        for (std::size_t v = 0; v < treeStates_.size(); ++v)
        {
            const ob::PlannerDataVertex vertex(treeStates_[v]);
            const bool isTarget = std::find(treeTargets_.begin(), treeTargets_.end(), v) != treeTargets_.end();
            index[v] = v == 0     ? data.addStartVertex(vertex)
                       : isTarget ? data.addGoalVertex(vertex)
                                  : data.addVertex(vertex);
        }
        for (const TreeEdge &edge : treeEdges_)
            data.addEdge(index[edge.from], index[edge.to], ob::PlannerDataEdge(), ob::Cost(edge.length));
    }
}  // namespace needleplan
