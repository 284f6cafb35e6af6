// needleplan: plans a multi-target, single-puncture needle insertion from a problem file.
#include "Summary.h"

#include "needleplan/Limits.h"
#include "needleplan/plan/PlanSampling.h"
#include "needleplan/plan/PlanWriter.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemValidation.h"
#include "needleplan/plan/SlicerScene.h"
#include "needleplan/solver/ProblemSolver.h"

#include <boost/program_options.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace po = boost::program_options;
using namespace needleplan;

namespace
{
    /** Exit codes: documented in the README. */
    constexpr int kExitPlanned = 0;
    constexpr int kExitBadInput = 1;
    constexpr int kExitNoPlan = 2;

    const char *kUsage = "usage: needleplan plan PROBLEM.json [-o PLAN.json] [--map MAP.csv] [--path PATH.csv] "
                         "[--slicer DIR] [--threads N] "
                         "[--no-prefilter] [--pareto N] [--quiet]";

    /** "6 orders, exhaustive", "branch and bound over 40320 orders", "beam search (width 1024)". */
    std::string orderSearchText(const Problem &problem)
    {
        const std::size_t n = problem.targets.size();
        double orders = 1.0;
        for (std::size_t i = 2; i <= n; ++i)
            orders *= double(i);
        std::ostringstream text;
        switch (orderSearchFor(n, problem.orderSearch, problem.intermediateTurns))
        {
            case OrderSearch::Exhaustive:
                text << orders << " orders, exhaustive";
                break;
            case OrderSearch::BranchAndBound:
                text << "branch and bound over " << orders << " orders";
                break;
            case OrderSearch::Beam:
                text << "beam search over " << orders << " orders (width " << problem.beamWidth << ")";
                break;
        }
        return text.str();
    }

    /** Tip samples of --path per radian of arc: points at most R / 200 apart along the arcs, so
        at most about 1257 per step (no arc or retraction exceeds a full turn). */
    constexpr double kPathSamplesPerRadian = 200.0;

    /** Help text of --path: the CSV's columns. */
    const char *kPathHelp =
        "write the plan's sampled tip path (CSV) here: the tip at the port, then every insertion and "
        "retraction sampled at most R/200 apart and every spin, executed with the library's exact "
        "kinematics. Columns: step (index into the plan's steps, from 0; -1 for the first row, the "
        "tip at the port), action (start, insert, retract or spin: the step that moved the tip "
        "here), x, y, z (tip position), heading_x, heading_y, heading_z (unit tangent), bevel_x, "
        "bevel_y, bevel_z (unit bevel direction, towards the arc's centre); 17 significant digits. "
        "Only the header when there is no plan";

    /** The plan's tip path as the CSV of --path. */
    void writePathCsv(std::ostream &out, const Plan &plan)
    {
        out << "step,action,x,y,z,heading_x,heading_y,heading_z,bevel_x,bevel_y,bevel_z\n";
        if (!plan.feasible)
            return;
        out << std::setprecision(17);
        for (const TipSample &sample : sampleTipMotion(plan, plan.radius / kPathSamplesPerRadian))
        {
            const char *action = "start";
            if (sample.step >= 0)
                switch (plan.steps[std::size_t(sample.step)].action)
                {
                    case PlanStep::Action::Insert:
                        action = "insert";
                        break;
                    case PlanStep::Action::Retract:
                        action = "retract";
                        break;
                    case PlanStep::Action::Spin:
                        action = "spin";
                        break;
                }
            out << sample.step << "," << action;
            for (const Eigen::Vector3d *v :
                 {&sample.frame.position(), &sample.frame.heading(), &sample.frame.bevel()})
                out << "," << v->x() << "," << v->y() << "," << v->z();
            out << "\n";
        }
    }

    /** Progress on stderr: rewritten in place on a terminal, a few lines otherwise (the first
        port done, then every quarter), so that a long search says early that it runs. */
    class ProgressReporter
    {
    public:
        explicit ProgressReporter(bool enabled) : enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0)
        {
        }
        void operator()(std::size_t done, std::size_t total)
        {
            if (!enabled_)
                return;
            const int percent = int(100 * done / total);
            const int step = terminal_ ? 1 : 25;
            if (percent / step == lastShown_ / step && done != total)
                return;
            lastShown_ = percent;
            std::cerr << (terminal_ ? "\r" : "") << "needleplan: damage map " << percent << "% (" << done << "/"
                      << total << " ports)" << (terminal_ && done != total ? "" : "\n") << std::flush;
        }

    private:
        bool enabled_;
        bool terminal_;
        int lastShown_{-100};  // below every step: the first port done is shown
    };

    struct Options
    {
        std::string command, problem, planPath, mapPath, pathPath, slicerDir;
        int threads{0};
        int pareto{-1};  // print least damage for 0 .. pareto intermediate turns
        bool noPrefilter{false}, quiet{false};
    };

    Options parseArguments(int argc, char **argv)
    {
        Options o;
        po::options_description named("options");
        po::options_description_easy_init add = named.add_options();
        add("help,h", "show this help");
        add("output,o", po::value(&o.planPath), "write the plan JSON here");
        add("map", po::value(&o.mapPath), "write the damage maps (CSV) here");
        add("path", po::value(&o.pathPath), kPathHelp);
        add("slicer", po::value(&o.slicerDir),
            "write the plan for 3D Slicer into this directory (created if missing): path.mrk.json "
            "(path_K.mrk.json per puncture), points.mrk.json, channel.ply and obstacle_K_NAME.ply per mesh; "
            "files of those names already there are removed first, with or without a plan");
        add("threads", po::value(&o.threads), "worker threads (default: all hardware threads)");
        add("no-prefilter", po::bool_switch(&o.noPrefilter), "switch the reachability tori pre-filter off");
        add("pareto", po::value(&o.pareto), "also print the least damage with 0 .. N intermediate turns (N <= 3)");
        add("quiet", po::bool_switch(&o.quiet), "no progress on stderr");
        po::options_description hidden;
        hidden.add_options()("command", po::value(&o.command))("problem", po::value(&o.problem));
        po::options_description all;
        all.add(named).add(hidden);
        po::positional_options_description positional;
        positional.add("command", 1).add("problem", 1);
        po::variables_map vm;
        po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
        po::notify(vm);
        if (vm.count("help"))
        {
            std::cout << kUsage << "\n" << named;
            std::exit(kExitPlanned);
        }
        if (o.command != "plan" || o.problem.empty())
            throw po::error(o.command.empty() || o.command == "plan" ? "a problem file is needed"
                                                                       : "unknown command '" + o.command + "'");
        if (o.threads < 0 || o.threads > limit::kMaxThreads)
            throw po::error("--threads must be between 0 (all hardware threads) and " +
                            std::to_string(limit::kMaxThreads));
        if (vm.count("pareto") && (o.pareto < 0 || o.pareto > 3))
            throw po::error("--pareto must be between 0 and 3");
        // "-o --quiet" would write the plan to a file named --quiet.
        const std::pair<const char *, const std::string *> files[] = {
            {"--output", &o.planPath}, {"--map", &o.mapPath}, {"--path", &o.pathPath}, {"--slicer", &o.slicerDir}};
        for (const auto &[option, file] : files)
        {
            if (file->rfind("--", 0) == 0)
                throw po::error(std::string(option) + " needs a file name, not the option '" + *file + "'");
            if (vm.count(option + 2) && file->empty())
                throw po::error(std::string(option) + " needs a name, not an empty one");
        }
        return o;
    }

    /** The problems --pareto solves, 0 .. N intermediate turns per target, each checked as a
        problem file asking for them would be (the work limit too) before any is solved. */
    std::vector<Problem> paretoProblems(const Problem &problem, int pareto)
    {
        std::vector<Problem> problems;
        for (int k = 0; k <= pareto; ++k)
        {
            problems.push_back(problem);
            problems.back().intermediateTurns = unsigned(k);
            try
            {
                validateProblem(problems.back());
            }
            catch (const ProblemError &e)
            {
                throw std::runtime_error("--pareto " + std::to_string(pareto) + ": with " + std::to_string(k) +
                                         " intermediate turns, " + e.what());
            }
        }
        return problems;
    }

    /** The trade-off between spins and damage: the best plan with at most 0, 1, ... intermediate
        turns per target, each solved on its own. */
    void printPareto(const std::vector<Problem> &problems, const Options &o)
    {
        std::cout
            << "\nIntermediate turns against tissue damage (--pareto; each row allows up to that many per target):\n"
            << "  turns  tissue damage   spins  order      port\n";
        for (int k = 0; k < int(problems.size()); ++k)
        {
            const Problem &limited = problems[std::size_t(k)];
            const auto start = std::chrono::steady_clock::now();
            const Plan plan = solveProblem(limited, unsigned(o.threads)).plan;
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::ostringstream row;
            row << "  " << std::left << std::setw(7) << k;
            if (plan.feasible)
            {
                std::string order;
                for (int t : plan.order)
                    order += (order.empty() ? "" : "-") + std::to_string(t);
                std::ostringstream port;
                port << std::fixed << std::setprecision(4) << "(" << plan.port.x() << ", " << plan.port.y() << ")";
                // Several punctures: the first one's port, and how many; the order runs through all.
                if (const std::size_t punctures = puncturesOf(plan).size(); punctures > 1)
                    port << " and " << punctures - 1 << " more";
                row << std::setw(16) << std::fixed << std::setprecision(5) << plan.tissueDamage << std::setw(7)
                    << plan.turns << std::setw(11) << order << std::setw(18) << port.str();
            }
            else
                row << std::setw(41) << "no plan";
            row << std::defaultfloat << std::setprecision(3) << " (" << seconds << " s)";
            std::cout << row.str() << "\n";
        }
    }

    /** The files \e problem (read from \e problemFile) was read from: the Slicer files must
        replace none of them. */
    std::vector<std::string> inputFiles(const Problem &problem, const std::string &problemFile)
    {
        std::vector<std::string> files{problemFile};
        if (!problem.targetsFile.empty())
            files.push_back(problem.targetsFile);
        for (const MeshObstacle &mesh : problem.meshes)
            files.push_back(mesh.file);
        return files;
    }

    /** --slicer DIR: the plan's Slicer files, in a directory made if missing, where an earlier
        plan's are removed first; without a plan only that (a scene left beside no plan would
        show a plan that is not this problem's). */
    void writeSlicerFiles(const Problem &problem, const std::string &problemFile, const Plan &plan,
                          const std::string &directory)
    {
        std::error_code ec;
        if (!plan.feasible)
        {
            if (std::filesystem::is_directory(directory, ec))
                clearSlicerScene(directory, inputFiles(problem, problemFile));
            return;
        }
        std::filesystem::create_directories(directory, ec);
        if (ec || !std::filesystem::is_directory(directory))
            throw std::runtime_error(directory + ": cannot make the directory for the Slicer files");
        clearSlicerScene(directory, inputFiles(problem, problemFile));
        writeSlicerScene(problem, plan, directory);
    }

    int run(const Options &o)
    {
        Problem problem = readProblemFile(o.problem);
        if (o.noPrefilter)
            problem.reachabilityFilter = false;
        const std::vector<Problem> pareto = o.pareto >= 0 ? paretoProblems(problem, o.pareto) : std::vector<Problem>{};
        ProgressReporter progress(!o.quiet);
        const auto start = std::chrono::steady_clock::now();
        const Solution solution = solveProblem(problem, unsigned(o.threads), std::ref(progress));
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        std::cout << "needleplan: " << o.problem << "\n  " << problem.targets.size() << " targets, "
                  << problem.ports.nx << " x " << problem.ports.ny << " ports, " << orderSearchText(problem)
                  << ", N12 = " << problem.rotationSamples << ", reachability filter "
                  << (problem.reachabilityFilter ? "on" : "off")
                  << (problem.steering == Steering::BoundedCurvature ? ", bounded curvature" : "")
                  << (problem.entryDirection == EntryDirection::Normal ? ", template (along the normal)" : "")
                  << ", solved in "
                  << seconds << " s\n\n";
        printSummary(std::cout, problem, solution);
        if (o.pareto >= 0)
            printPareto(pareto, o);

        if (!o.planPath.empty())
            writePlanFile(solution.plan, o.planPath);
        if (!o.mapPath.empty())
        {
            std::ofstream map(o.mapPath);
            const bool placed = !isIdentityFrame(problem.portFrame);  // a template's maps are in (u, v)
            solution.search.maps.writeCsv(map, placed ? "u" : "x", placed ? "v" : "y");
            if (!map.flush())  // a short file is only buffered until here
                throw std::runtime_error(o.mapPath + ": cannot write the damage map");
        }
        if (!o.pathPath.empty())
        {
            std::ofstream path(o.pathPath);
            // Several punctures: the first one's path (docs/format.md, "Plan").
            writePathCsv(path, solution.plan.punctures > 1 ? solution.plan.puncturePlans.front() : solution.plan);
            if (!path.flush())
                throw std::runtime_error(o.pathPath + ": cannot write the tip path");
        }
        if (!o.slicerDir.empty())
            writeSlicerFiles(problem, o.problem, solution.plan, o.slicerDir);
        return solution.plan.feasible ? kExitPlanned : kExitNoPlan;
    }
}  // namespace

namespace
{
    /** \e message on one line: a file name may hold a newline or another control character,
        which is written escaped, as JSON writes it. */
    std::string oneLine(const std::string &message)
    {
        std::string line;
        for (const char c : message)
        {
            const auto byte = static_cast<unsigned char>(c);
            if (byte >= 0x20 && byte != 0x7F)
                line += c;
            else if (c == '\n')
                line += "\\n";
            else if (c == '\r')
                line += "\\r";
            else if (c == '\t')
                line += "\\t";
            else
            {
                char escaped[8];
                std::snprintf(escaped, sizeof escaped, "\\u%04X", unsigned(byte));
                line += escaped;
            }
        }
        return line;
    }
}  // namespace

int main(int argc, char **argv)
{
    Options options;
    try
    {
        options = parseArguments(argc, argv);
    }
    catch (const po::error &e)
    {
        std::cerr << "needleplan: error: " << oneLine(e.what()) << " (" << kUsage << ")\n";
        return kExitBadInput;
    }
    try
    {
        return run(options);
    }
    catch (const std::exception &e)  // ProblemError, MeshError, a file that cannot be written
    {
        std::cerr << "needleplan: error: " << oneLine(e.what()) << "\n";
    }
    return kExitBadInput;
}
