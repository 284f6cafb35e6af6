// The benchmark runner, in the spirit of OMPL.app's ompl_benchmark: one config names the
// problems, the planners, the time limit, the run count and the seed; for every problem it runs
// ompl::tools::Benchmark (geometric: every planner answers with tip states) and writes an OMPL benchmark log
// (logs/PROBLEM.log) that ompl_benchmark_statistics turns into a Planner Arena database.
// Every run adds the properties "tissue damage REAL", "targets reached INTEGER", "punctures
// INTEGER", "turns INTEGER", "max target error REAL" and "curvature fraction REAL" (the inserted
// length's mean curvature over 1/R: 1 in the paper's model, below 1 where an answer bends less),
// and the baselines "measured damage REAL" (their inserted length measured from their states);
// anytime planners report their best damage over time as progress. Each run's answer is written
// to plans/PROBLEM/PLANNER-RUN.json (a docs/format.md plan for needleplan, the tip states of every
// branch for the baselines) so that it can be replayed, and baselines.json holds each problem's
// steering and its one-puncture-per-target baselines.
//
// Planners: "needleplan" (MultiTargetInsertionPlanner) and, as SequentialTargetsPlanner
// baselines, the stock control planners "RRT", "SST", "KPIECE1", "EST", "PDST" and "RRT
// (arc steering)", OMPL's geometric RRT on NeedleStateSpace with the ArcMotionValidator.
//
// One model for every planner: a problem's needle.steering decides it (makeNeedleStateSpace).
// With "bounded_curvature" the state space is duty-cycled, so the arc-steering RRT extends with
// the space's own steering and interpolation (the shortest path of curvature <= 1/R, an arc of
// radius R then straight, the search's CS path), ArcMotionValidator checks both pieces, and the
// control baselines get NeedleControlSpace's third control, the curvature fraction in [0, 1],
// which OMPL's uniform control sampler draws with the other two and NeedleStatePropagator
// applies exactly. needleplan plans the same model (applyProblem sets its steering).
//
// Usage: planner_arena_benchmark CONFIG.json OUT_DIR
#include "needleplan/Limits.h"
#include "needleplan/geometry/Angles.h"
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/planners/MultiTargetGoal.h"
#include "needleplan/planners/MultiTargetInsertionPlanner.h"
#include "needleplan/planners/ProblemSetup.h"
#include "needleplan/planners/SequentialTargetsPlanner.h"
#include "needleplan/search/IndependentInsertions.h"
#include "needleplan/solver/ProblemSolver.h"
#include "needleplan/statespaces/NeedleControlSpace.h"
#include "needleplan/statespaces/NeedleStatePropagator.h"
#include "needleplan/statespaces/ArcMotionValidator.h"
#include "needleplan/statespaces/EnvironmentValidityChecker.h"
#include "needleplan/validity/ObstacleEnvironment.h"
#include "support/ProgramArguments.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <nlohmann/json.hpp>
#include <ompl/control/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

using namespace needleplan;
namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;
namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
    struct Config
    {
        std::vector<fs::path> problems;
        std::vector<std::string> planners;
        double timeLimit{10.0};
        unsigned runs{10};
        std::uint32_t seed{1};
        double targetTolerance{0.05};  // how near a baseline's tip must come to a target
        unsigned startPorts{5};        // baselines start from startPorts x startPorts ports of the region
        bool aimedStarts{false};       // and, with a free first heading, also aimed at each target
    };

    Config readConfig(const fs::path &file)
    {
        std::ifstream in(file);
        if (!in)
            throw std::runtime_error(file.string() + ": cannot open");
        const json doc = json::parse(in);
        for (const auto &[key, value] : doc.items())
            if (key != "problems" && key != "planners" && key != "time_limit" && key != "runs" && key != "seed" &&
                key != "target_tolerance" && key != "start_ports" && key != "start_headings")
                throw std::runtime_error(file.string() + ": unknown field '" + key + "'");
        Config c;
        for (const std::string p : doc.at("problems"))
            c.problems.push_back(fs::absolute(file.parent_path() / p).lexically_normal());
        c.planners = doc.at("planners").get<std::vector<std::string>>();
        c.timeLimit = doc.value("time_limit", c.timeLimit);
        c.runs = doc.value("runs", c.runs);
        c.seed = doc.value("seed", c.seed);
        c.targetTolerance = doc.value("target_tolerance", c.targetTolerance);
        c.startPorts = doc.value("start_ports", c.startPorts);
        const std::string headings = doc.value("start_headings", std::string("normal"));
        if (headings != "normal" && headings != "aimed")
            throw std::runtime_error(file.string() + ": start_headings must be \"normal\" or \"aimed\", not \"" +
                                     headings + "\"");
        c.aimedStarts = headings == "aimed";
        if (c.problems.empty() || c.planners.empty() || !(c.timeLimit > 0.0) || c.runs < 1 || c.startPorts < 1 ||
            !(c.targetTolerance > 0.0))
            throw std::runtime_error(file.string() + ": needs problems, planners, time_limit > 0, runs >= 1, "
                                                     "start_ports >= 1 and target_tolerance > 0");
        return c;
    }

    std::string fullPrecision(double value)
    {
        std::ostringstream out;
        out << std::setprecision(17) << value;
        return out.str();
    }

    /** The checks every planner shares: FCL validity of tip states and exact arc checks. */
    void setValidity(const ob::SpaceInformationPtr &si, const Problem &problem)
    {
        std::vector<TriangleMesh> meshes;
        std::vector<MeshSurface> surfaces;
        for (const MeshObstacle &m : problem.meshes)
        {
            meshes.push_back(m.mesh);
            surfaces.push_back(m.surface);
        }
        auto environment = std::make_shared<ObstacleEnvironment>(problem.spheres, problem.boxes, std::move(meshes),
                                                                 std::move(surfaces));
        si->setStateValidityChecker(std::make_shared<EnvironmentValidityChecker>(
            si, environment, 0.5 * problem.needleDiameter, problem.ports.z));
        si->setStateValidityCheckingResolution(0.005);
        si->setMotionValidator(std::make_shared<ArcMotionValidator>(si, makeArcValidator(problem)));
    }

    /** The geometric set-up the benchmark runs on (needleplan and the arc-steering RRT). */
    std::unique_ptr<og::SimpleSetup> makeSetup(const std::shared_ptr<NeedleStateSpace> &space, const Problem &problem)
    {
        auto setup = std::make_unique<og::SimpleSetup>(space);
        setValidity(setup->getSpaceInformation(), problem);
        return setup;
    }

    /** The needle's control formulation over the same state space, for the control baselines:
        insertion speed and spin rate, and over a duty-cycled space (bounded curvature) the
        curvature fraction, all three drawn by OMPL's uniform control sampler. */
    oc::SpaceInformationPtr makeControlSi(const std::shared_ptr<NeedleStateSpace> &space, const Problem &problem)
    {
        auto controls = std::make_shared<NeedleControlSpace>(space, 1.0, M_PI);
        if (controls->getDimension() != (space->isDutyCycled() ? 3u : 2u))
            throw std::runtime_error("the control baselines would not plan the problem's needle.steering");
        auto si = std::make_shared<oc::SpaceInformation>(space, controls);
        si->setStatePropagator(std::make_shared<NeedleStatePropagator>(si));
        si->setPropagationStepSize(0.02);
        si->setMinMaxControlDuration(1, 25);
        setValidity(si, problem);
        si->setup();
        return si;
    }

    /** The heading nearest to the unit \e direction within \e maxAngleDeg (if set) of the unit
        skin \e normal: the direction itself, or the cone's heading in their plane; nothing for
        a direction out of the tissue or along the normal's opposite, which no port aims at. */
    std::optional<Eigen::Vector3d> entryConeHeading(const Eigen::Vector3d &direction, const Eigen::Vector3d &normal,
                                                    const std::optional<double> &maxAngleDeg)
    {
        const double along = direction.dot(normal);
        if (!(along > 0.0))
            return std::nullopt;
        const double cosLimit = maxAngleDeg ? std::cos(*maxAngleDeg * kPi / 180.0) : -1.0;
        if (along >= cosLimit)
            return direction;
        const Eigen::Vector3d side = (direction - along * normal).normalized();  // not 0: along < 1
        return Eigen::Vector3d(cosLimit * normal + std::sqrt(std::max(0.0, 1.0 - cosLimit * cosLimit)) * side);
    }

    /** Baselines start from a coarse grid of the port region (a template's holes with one),
        heading along the skin normal; with \e aimed, where the first heading is free, as
        needleplan's is, also aimed at each target (the nearest heading the entry-angle limit
        allows). */
    void addStartPorts(const Problem &problem, og::SimpleSetup &setup, unsigned perSide, bool aimed)
    {
        PortGrid grid = problem.ports;
        grid.nx = std::min<std::size_t>(grid.nx, perSide);
        grid.ny = std::min<std::size_t>(grid.ny, perSide);
        const Eigen::Vector3d normal = problem.portFrame.linear() * Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d normalBevel = problem.portFrame.linear() * Eigen::Vector3d::UnitX();
        for (std::size_t i = 0; i < grid.size(); ++i)
        {
            const Eigen::Vector3d port = problem.portFrame * grid.port(i);
            std::vector<TipFrame> frames{TipFrame(port, normal, normalBevel)};
            if (aimed && problem.entryDirection == EntryDirection::Free)
                for (const Eigen::Vector3d &target : problem.targets)
                    if (const auto heading =
                            entryConeHeading((target - port).normalized(), normal, problem.limits.maxEntryAngleDeg))
                        frames.emplace_back(port, *heading, heading->unitOrthogonal());
            for (const TipFrame &frame : frames)
            {
                ob::ScopedState<> start(setup.getStateSpace());
                NeedleStateSpace::setTipFrame(start.get(), frame);
                if (setup.getSpaceInformation()->isValid(start.get()))
                    setup.addStartState(start);
            }
        }
    }

    ob::PlannerPtr makeBaseline(const ob::SpaceInformationPtr &si, const oc::SpaceInformationPtr &controlSi,
                                const std::string &name, double stageTime)
    {
        SequentialTargetsPlanner::InnerAllocator inner;
        if (name == "RRT")
            inner = [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::RRT>(controlSi); };
        else if (name == "SST")
            inner = [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::SST>(controlSi); };
        else if (name == "KPIECE1")
            inner = [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::KPIECE1>(controlSi); };
        else if (name == "EST")
            inner = [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::EST>(controlSi); };
        else if (name == "PDST")
            inner = [controlSi](const ob::SpaceInformationPtr &) { return std::make_shared<oc::PDST>(controlSi); };
        else if (name == "RRT (arc steering)")
            inner = [](const ob::SpaceInformationPtr &s) {
                auto rrt = std::make_shared<og::RRT>(s);
                rrt->setRange(0.4);
                rrt->setGoalBias(0.1);
                return rrt;
            };
        else
            throw std::runtime_error("unknown planner '" + name + "'");
        auto planner = std::make_shared<SequentialTargetsPlanner>(si, inner, "sequential " + name);
        // SST refines until its time is up, so it gets a share per target; the others stop at
        // their first solution and may use the time left.
        planner->setStageTime(name == "SST" ? stageTime : 0.0);
        // The model the inner planner plans with, read off what it is given (the duty-cycled
        // space, the third control), as read-only parameters: the log records them beside
        // needleplan's own "steering".
        const bool geometric = name == "RRT (arc steering)";
        const bool bounded =
            geometric ? si->getStateSpace()->as<NeedleStateSpace>()->isDutyCycled()
                      : controlSi->getControlSpace()->getDimension() > NeedleControlSpace::CURVATURE_FRACTION;
        const std::string steering = steeringName(bounded ? Steering::BoundedCurvature : Steering::ConstantCurvature);
        const std::string controls = geometric ? "none (the state space's steering)"
                                               : bounded ? "insertion_speed spin_rate curvature_fraction"
                                                         : "insertion_speed spin_rate";
        for (const auto &[key, value] : {std::pair{"steering", steering}, std::pair{"controls", controls}})
            planner->params().declareParam<std::string>(
                key, [key = std::string(key), value = value](const std::string &v) {
                    if (v != value)
                        throw std::runtime_error(key + " is set by the problem, not the config");
                },
                [value = value] { return value; });
        return planner;
    }

    /** The largest target miss of \e plan, replayed with the library's tip kinematics. */
    double maxTargetError(const Plan &plan, const Problem &problem)
    {
        TipFrame tip(plan.port, plan.insertionDirection, plan.bevelDirection);
        double worst = 0.0;
        for (const PlanStep &step : plan.steps)
            switch (step.action)
            {
                case PlanStep::Action::Insert:
                    // Bounded curvature: a step may bend less than 1/R (straight at 0).
                    step.curvature ? tip.bend(step.value, *step.curvature) : tip.insert(step.value, problem.radius);
                    if (step.reachesTarget > 0)
                        worst = std::max(
                            worst, (tip.position() - problem.targets[std::size_t(step.reachesTarget - 1)]).norm());
                    break;
                case PlanStep::Action::Retract:
                    step.curvature ? tip.bend(-step.value, *step.curvature)
                                   : tip.retract(step.value, problem.radius);
                    break;
                case PlanStep::Action::Spin:
                    tip.spin(step.value);
                    break;
            }
        return worst;
    }

    /** needleplan's plan: the length-weighted mean of each insertion's curvature times R. */
    double curvatureFraction(const Plan &plan, const Problem &problem)
    {
        double length = 0.0, bent = 0.0;
        for (const PlanStep &step : plan.steps)
            if (step.action == PlanStep::Action::Insert)
            {
                length += step.value;
                bent += step.value * step.curvatureFor(problem.radius) * problem.radius;
            }
        return length > 0.0 ? bent / length : 1.0;
    }

    /** The inserted length and the length times curvature times R of the motion from \e a to
        \e b of a baseline's branch: either one of the space's primitives (the geometric RRT's
        edges: a spin, an arc of radius R and, duty-cycled, a straight piece) or one propagation
        step of a control (a screw of constant body twist: bending kappa about t x b, spin about
        t, insertion along t), recovered exactly from the two poses: the body rotation's log is
        (0, kappa s, phi) and the body translation is J(log) (0, 0, s), J the left Jacobian of SO(3). */
    std::pair<double, double> bentLength(const NeedleStateSpace &space, const ob::State *a, const ob::State *b)
    {
        const TipMotion motion = space.motion(a, b);
        const double radius = space.getRadius();
        switch (motion.kind)
        {
            case TipMotion::Kind::Stay:
            case TipMotion::Kind::Spin:
            case TipMotion::Kind::Retract:
                return {0.0, 0.0};
            case TipMotion::Kind::Insert:
                return {motion.steering.length, motion.steering.arcLength() * motion.steering.curvature * radius};
            case TipMotion::Kind::None:
                break;
        }
        const TipFrame from = NeedleStateSpace::getTipFrame(a), to = NeedleStateSpace::getTipFrame(b);
        Eigen::Matrix3d ra, rb;
        ra << from.bevel(), from.heading().cross(from.bevel()), from.heading();
        rb << to.bevel(), to.heading().cross(to.bevel()), to.heading();
        const Eigen::AngleAxisd log(ra.transpose() * rb);
        const Eigen::Vector3d w = log.angle() * log.axis();
        const double theta = w.norm();
        // J(w) = I + (1 - cos)/theta^2 [w]x + (theta - sin)/theta^3 [w]x^2, by series near 0.
        const double c1 = theta < 1e-4 ? 0.5 - theta * theta / 24.0 : (1.0 - std::cos(theta)) / (theta * theta);
        const double c2 =
            theta < 1e-4 ? 1.0 / 6.0 - theta * theta / 120.0 : (theta - std::sin(theta)) / (theta * theta * theta);
        Eigen::Matrix3d cross;
        cross << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
        const Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity() + c1 * cross + c2 * cross * cross;
        const double s = jacobian.lu().solve(ra.transpose() * (to.position() - from.position())).z();
        return {s, w.y() * radius};
    }

    /** A baseline's answer measured from its states alone: the length inserted along every
        branch and the curvature fraction, the same mean as curvatureFraction(Plan). */
    struct Measured
    {
        double length{0.0};
        double fraction{1.0};
    };
    Measured measure(const SequentialTargetsPlanner &baseline, const NeedleStateSpace &space)
    {
        double length = 0.0, bent = 0.0;
        for (const og::PathGeometric &branch : baseline.getBranches())
            for (unsigned i = 0; i + 1 < branch.getStateCount(); ++i)
            {
                const auto [s, k] = bentLength(space, branch.getState(i), branch.getState(i + 1));
                length += s;
                bent += k;
            }
        return {length, length > 0.0 ? bent / length : 1.0};
    }

    json statesJson(const og::PathGeometric &path)
    {
        json states = json::array();
        for (unsigned i = 0; i < path.getStateCount(); ++i)
        {
            const TipFrame f = NeedleStateSpace::getTipFrame(path.getState(i));
            states.push_back({{"p", {f.position().x(), f.position().y(), f.position().z()}},
                              {"t", {f.heading().x(), f.heading().y(), f.heading().z()}},
                              {"b", {f.bevel().x(), f.bevel().y(), f.bevel().z()}}});
        }
        return states;
    }

    void record(const ob::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run, const Problem &problem,
                const fs::path &planDir, std::map<std::string, int> &runNumbers)
    {
        const int number = runNumbers[planner->getName()]++;
        std::string file = planner->getName() + "-" + std::to_string(number) + ".json";
        for (char &c : file)
            if (c == ' ' || c == '(' || c == ')')
                c = '_';
        run["punctures INTEGER"] = "1";
        // needleplan's path is the needle's own motions (ArcMotionValidator), so OMPL's own
        // "correct solution" and "solution length" (the tissue damage) stand as OMPL records them.
        if (const auto *ours = dynamic_cast<const MultiTargetInsertionPlanner *>(planner.get()))
        {
            const Plan &plan = ours->getPlan();
            run["tissue damage REAL"] = plan.feasible ? fullPrecision(plan.tissueDamage) : "";
            run["targets reached INTEGER"] = std::to_string(plan.feasible ? plan.order.size() : 0);
            run["turns INTEGER"] = std::to_string(plan.turns);
            run["max target error REAL"] = plan.feasible ? fullPrecision(maxTargetError(plan, problem)) : "";
            run["curvature fraction REAL"] = plan.feasible ? fullPrecision(curvatureFraction(plan, problem)) : "";
            std::ofstream(planDir / file) << planToJson(plan);
            return;
        }
        // The control baselines' paths are helices between dense states, which no single needle
        // motion joins: OMPL's path check refuses them and its length only approximates the
        // damage, so the runner records, for every baseline alike, whether every target was
        // reached and the exact damage (the geometric RRT's path passes OMPL's check as well).
        const auto &baseline = dynamic_cast<const SequentialTargetsPlanner &>(*planner);
        const bool all = baseline.getTargetsReached() == problem.targets.size();
        run["tissue damage REAL"] = all ? fullPrecision(baseline.getTissueDamage()) : "";
        run["targets reached INTEGER"] = std::to_string(baseline.getTargetsReached());
        run["turns INTEGER"] = std::to_string(baseline.getTurns());
        run["max target error REAL"] =
            baseline.getTargetsReached() > 0 ? fullPrecision(baseline.getMaxTargetError()) : "";
        // The planner sums speed x duration over its controls; the runner measures the same
        // length from the branches' states (an independent check that the damage is exact
        // for straight and bent motions alike) and the curvature they were inserted with.
        const Measured measured =
            measure(baseline, *planner->getSpaceInformation()->getStateSpace()->as<NeedleStateSpace>());
        run["curvature fraction REAL"] = baseline.getTargetsReached() > 0 ? fullPrecision(measured.fraction) : "";
        run["measured damage REAL"] = all ? fullPrecision(measured.length) : "";
        run["correct solution BOOLEAN"] = run["correct solution strict BOOLEAN"] = all ? "1" : "0";
        json doc;
        doc["planner"] = planner->getName();
        doc["tissue_damage"] = baseline.getTissueDamage();
        doc["branches"] = json::array();
        for (std::size_t b = 0; b < baseline.getBranches().size(); ++b)
            doc["branches"].push_back({{"reaches_target", baseline.getBranchTargets()[b] + 1},
                                       {"states", statesJson(baseline.getBranches()[b])}});
        std::ofstream(planDir / file) << doc.dump(1);
    }
}  // namespace

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("planner_arena_benchmark", argc, argv,
                                                           {"CONFIG.json", "OUT_DIR"}, 2);
    try
    {
        const Config config = readConfig(arguments.text(0, ""));
        ompl::RNG::setSeed(config.seed);  // before any planner exists: every run draws from it
        const fs::path out = arguments.text(1, "");
        fs::create_directories(out / "logs");
        json baselines = json::object();
        for (const fs::path &problemFile : config.problems)
        {
            const Problem problem = readProblemFile(problemFile.string());
            const std::string name = problemFile.stem().string();
            const fs::path planDir = out / "plans" / name;
            fs::create_directories(planDir);
            const std::shared_ptr<NeedleStateSpace> space = makeNeedleStateSpace(problem);
            const std::unique_ptr<og::SimpleSetup> setup = makeSetup(space, problem);
            const oc::SpaceInformationPtr controlSi = makeControlSi(space, problem);
            addStartPorts(problem, *setup, config.startPorts, config.aimedStarts);
            setup->setGoal(std::make_shared<MultiTargetGoal>(setup->getSpaceInformation(), problem.targets,
                                                             config.targetTolerance));
            ompl::tools::Benchmark benchmark(*setup, name);
            const double stageTime = config.timeLimit / double(problem.targets.size());
            for (const std::string &planner : config.planners)
            {
                if (planner == "needleplan")
                    benchmark.addPlannerAllocator([&problem, &setup](const ob::SpaceInformationPtr &si) {
                        auto ours = std::make_shared<MultiTargetInsertionPlanner>(si);
                        ob::ProblemDefinition scratch(si);  // applyProblem's goal: the benchmark's is kept
                        applyProblem(problem, scratch, *ours);
                        ours->setThreads(1);
                        (void)setup;
                        return ob::PlannerPtr(ours);
                    });
                else
                    benchmark.addPlanner(makeBaseline(setup->getSpaceInformation(), controlSi, planner, stageTime));
            }
            // Each planner reaches targets within its own tolerance, which the shared state space
            // records (MultiTargetGoal sets it, the baselines' stages read it): needleplan's 1e-9 R
            // (the scratch goal of applyProblem above sets it as the planner is allocated), the
            // baselines' target_tolerance. Set it again before every run, or the baselines would
            // have to hit each target to 1e-9 R after needleplan's allocation.
            benchmark.setPreRunEvent([&problem, &space, &config](const ob::PlannerPtr &planner) {
                const bool ours = dynamic_cast<const MultiTargetInsertionPlanner *>(planner.get()) != nullptr;
                space->setTargets(problem.targets,
                                  ours ? limit::kReachTolerance * problem.radius : config.targetTolerance);
            });
            std::map<std::string, int> runNumbers;
            benchmark.setPostRunEvent([&](const ob::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run) {
                record(planner, run, problem, planDir, runNumbers);
            });
            ompl::tools::Benchmark::Request request(config.timeLimit, 8192.0, config.runs, 0.05, false, false, false);
            benchmark.benchmark(request);
            benchmark.saveResultsToFile((out / "logs" / (name + ".log")).string().c_str());

            const std::shared_ptr<const ArcValidator> validator = makeArcValidator(problem);
            const IndependentInsertions flexible = independentFlexibleInsertions(
                problem.radius, problem.targets, problem.ports, problem.rotationSamples, validator.get());
            const IndependentInsertions straight =
                independentStraightInsertions(problem.targets, problem.ports, validator.get());
            baselines[name] = {{"targets", problem.targets.size()},
                               {"steering", steeringName(problem.steering)},
                               {"independent_flexible", flexible.feasible() ? json(flexible.total()) : json(nullptr)},
                               {"independent_straight", straight.feasible() ? json(straight.total()) : json(nullptr)}};
        }
        std::ofstream(out / "baselines.json") << baselines.dump(2);
        return 0;
    }
    catch (const std::exception &e)
    {
        std::cerr << "planner_arena_benchmark: " << e.what() << "\n";
        return 1;
    }
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("planner_arena_benchmark", argc, argv, run);
}
