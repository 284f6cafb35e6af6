// The command-line tool as a user runs it: problem files in, exit codes, stderr lines, plan and
// damage-map files out (docs/format.md, and the CLI contract in the README).
//
// Every case writes its problem to a fresh file under the system temp directory, runs the real
// binary (NEEDLEPLAN_CLI) through the shell with stdout and stderr captured to separate files,
// and checks what came back.
#include "support/PathReplay.h"
#include "support/Replay.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#ifndef NEEDLEPLAN_CLI
#error "NEEDLEPLAN_CLI must name the needleplan binary"
#endif
#ifndef NEEDLEPLAN_SOURCE_DIR
#error "NEEDLEPLAN_SOURCE_DIR must name the repository root"
#endif

namespace
{
    namespace fs = std::filesystem;
    using nlohmann::json;

    // ---------------------------------------------------------------------------------------
    // Scratch files
    // ---------------------------------------------------------------------------------------

    /** This process's scratch directory: removed at the end if every test passed. */
    const fs::path &scratchDir()
    {
        static const fs::path dir = [] {
            std::random_device rd;
            const fs::path d = fs::temp_directory_path() /
                               ("needleplan-clitest-" + std::to_string(getpid()) + "-" + std::to_string(rd()));
            fs::create_directories(d);
            return d;
        }();
        return dir;
    }

    class ScratchCleanup : public ::testing::Environment
    {
    public:
        void TearDown() override
        {
            if (::testing::UnitTest::GetInstance()->Passed())
            {
                std::error_code ignored;
                fs::remove_all(scratchDir(), ignored);
            }
            else
                std::cerr << "CliTest: scratch files kept in " << scratchDir() << "\n";
        }
    };
    [[maybe_unused]] ::testing::Environment *const kScratchCleanup =
        ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

    /** A path no earlier call returned: the current test's name, a counter and \e suffix. */
    fs::path freshPath(const std::string &suffix)
    {
        static std::atomic<int> counter{0};
        std::string test = "outside-test";
        if (const auto *info = ::testing::UnitTest::GetInstance()->current_test_info())
            test = std::string(info->test_suite_name()) + "." + info->name();
        for (char &c : test)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
                c = '_';
        return scratchDir() / (std::to_string(++counter) + "-" + test + "-" + suffix);
    }

    void writeFile(const fs::path &path, const std::string &text)
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
        if (!out)
            throw std::runtime_error("cannot write " + path.string());
    }

    /** The whole file, or nothing if it does not exist. */
    std::optional<std::string> readFile(const fs::path &path)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            return std::nullopt;
        std::ostringstream text;
        text << in.rdbuf();
        return text.str();
    }

    /** A problem text in a fresh .json file. */
    fs::path writeProblem(const std::string &text)
    {
        const fs::path path = freshPath("problem.json");
        writeFile(path, text);
        return path;
    }

    // ---------------------------------------------------------------------------------------
    // Running the CLI
    // ---------------------------------------------------------------------------------------

    struct CliRun
    {
        int exitCode{-1};  // the process's exit status; 128 + signal if it was killed
        std::string out;   // stdout
        std::string err;   // stderr
        std::string command;
    };

    std::string shellQuote(const std::string &s)
    {
        std::string q = "'";
        for (char c : s)
            q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    }

    CliRun runCli(const std::vector<std::string> &args)
    {
        const fs::path outPath = freshPath("stdout.txt");
        const fs::path errPath = freshPath("stderr.txt");
        CliRun run;
        run.command = shellQuote(NEEDLEPLAN_CLI);
        for (const std::string &a : args)
            run.command += " " + shellQuote(a);
        const std::string shell =
            run.command + " </dev/null >" + shellQuote(outPath.string()) + " 2>" + shellQuote(errPath.string());
        const int status = std::system(shell.c_str());
        if (status != -1 && WIFEXITED(status))
            run.exitCode = WEXITSTATUS(status);
        else if (status != -1 && WIFSIGNALED(status))
            run.exitCode = 128 + WTERMSIG(status);
        run.out = readFile(outPath).value_or("");
        run.err = readFile(errPath).value_or("");
        return run;
    }

    /** The run, for failure messages. */
    std::string describe(const CliRun &run)
    {
        return "command: " + run.command + "\nexit code: " + std::to_string(run.exitCode) + "\n--- stdout ---\n" +
               run.out + "--- stderr ---\n" + run.err + "--------------";
    }

    // ---------------------------------------------------------------------------------------
    // Checks on what came back
    // ---------------------------------------------------------------------------------------

    /** True if \e text has a word "nan", "inf" or "infinity" (any case, any sign), as printed for a
        non-finite double by iostreams, printf or JSON writers. Words such as "infeasible" do not
        count. */
    /** The --pareto table's row for \e turns in the command line's output (empty if none). */
    std::string paretoRow(const std::string &out, int turns)
    {
        const std::size_t table = out.find("Intermediate turns against tissue damage");
        if (table == std::string::npos)
            return {};
        std::istringstream rows(out.substr(table));
        const std::string start = "  " + std::to_string(turns) + " ";
        for (std::string line; std::getline(rows, line);)
            if (line.rfind(start, 0) == 0)
                return line;
        return {};
    }

    bool hasNonFinite(const std::string &text)
    {
        std::string word;
        auto bad = [&word] { return word == "nan" || word == "inf" || word == "infinity"; };
        for (char c : text)
        {
            if (std::isalpha(static_cast<unsigned char>(c)))
                word += char(std::tolower(static_cast<unsigned char>(c)));
            else
            {
                if (bad())
                    return true;
                word.clear();
            }
        }
        return bad();
    }

    std::size_t countNewlines(const std::string &text)
    {
        return std::size_t(std::count(text.begin(), text.end(), '\n'));
    }

    std::string toLower(std::string s)
    {
        for (char &c : s)
            c = char(std::tolower(static_cast<unsigned char>(c)));
        return s;
    }

    /** Expects \e err to be exactly one line ending in one newline. */
    void expectOneLine(const std::string &err, const std::string &context)
    {
        EXPECT_EQ(countNewlines(err), 1u) << "stderr must be exactly one line\n" << context;
        EXPECT_TRUE(!err.empty() && err.back() == '\n') << "stderr must end in a newline\n" << context;
    }

    std::optional<json> parseJson(const std::string &text)
    {
        json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
        if (doc.is_discarded())
            return std::nullopt;
        return doc;
    }

    /** Every number in \e doc is finite and nothing is null (a JSON writer dumps NaN as null). */
    void expectAllFinite(const json &doc, const std::string &path = "plan")
    {
        if (doc.is_null())
            ADD_FAILURE() << path << " is null (a NaN or infinity written as JSON?)";
        else if (doc.is_number_float())
            EXPECT_TRUE(std::isfinite(doc.get<double>())) << path << " = " << doc.get<double>();
        else if (doc.is_array())
            for (std::size_t i = 0; i < doc.size(); ++i)
                expectAllFinite(doc[i], path + "[" + std::to_string(i) + "]");
        else if (doc.is_object())
            for (const auto &item : doc.items())
                expectAllFinite(item.value(), path + "." + item.key());
    }

    std::vector<std::string> splitLines(const std::string &text)
    {
        std::vector<std::string> lines;
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);)
            lines.push_back(line);
        return lines;
    }

    std::vector<std::string> splitCells(const std::string &line)
    {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream in(line);
        while (std::getline(in, cell, ','))
            cells.push_back(cell);
        if (!line.empty() && line.back() == ',')
            cells.emplace_back();
        return cells;
    }

    /** A damage map CSV: the docs/format.md header, one row per port, every numeric cell a finite
        number or empty. Returns the data rows, split into cells. */
    std::vector<std::vector<std::string>> checkMapCsv(const std::string &csv, std::size_t ports)
    {
        EXPECT_FALSE(hasNonFinite(csv)) << "map CSV:\n" << csv;
        const std::vector<std::string> lines = splitLines(csv);
        EXPECT_EQ(lines.size(), ports + 1) << "a header and one row per port expected:\n" << csv;
        if (lines.empty())
            return {};
        const std::vector<std::string> header = splitCells(lines[0]);
        EXPECT_GE(header.size(), 7u) << lines[0];
        EXPECT_EQ(lines[0].rfind("ix,iy,x,y,min_damage,best_order,order_", 0), 0u) << lines[0];
        std::vector<std::vector<std::string>> rows;
        for (std::size_t r = 1; r < lines.size(); ++r)
        {
            std::vector<std::string> cells = splitCells(lines[r]);
            EXPECT_EQ(cells.size(), header.size()) << "row " << r << ": " << lines[r];
            for (std::size_t c = 0; c < cells.size(); ++c)
            {
                if (c == 5 || cells[c].empty())  // best_order is a label, not a number
                    continue;
                char *end = nullptr;
                const double v = std::strtod(cells[c].c_str(), &end);
                EXPECT_TRUE(end != cells[c].c_str() && *end == '\0' && std::isfinite(v))
                    << "row " << r << ", column " << c << ": '" << cells[c] << "'";
            }
            rows.push_back(std::move(cells));
        }
        return rows;
    }

    // ---------------------------------------------------------------------------------------
    // Problem texts
    // ---------------------------------------------------------------------------------------

    /** A problem document as (key, raw JSON value text) members, written in order. It starts as a
        small valid problem (the paper's Example 1 targets on a 5 x 5 port grid) that the cases
        change one member at a time. */
    class ProblemText
    {
    public:
        ProblemText()
            : members_{{"needle", R"({"radius": 1.5})"},
                       {"targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.1, 0.5, 1.6]])"},
                       {"ports", R"({"x": [0.0, 1.0], "y": [0.0, 1.0], "z": 0.0, "grid": [5, 5]})"},
                       {"search", R"({"rotation_samples": 36})"}}
        {
        }

        /** Replaces the member \e key, or appends it. */
        ProblemText &set(const std::string &key, const std::string &rawValue)
        {
            for (auto &m : members_)
                if (m.first == key)
                {
                    m.second = rawValue;
                    return *this;
                }
            members_.emplace_back(key, rawValue);
            return *this;
        }

        ProblemText &drop(const std::string &key)
        {
            members_.erase(std::remove_if(members_.begin(), members_.end(),
                                          [&key](const auto &m) { return m.first == key; }),
                           members_.end());
            return *this;
        }

        std::string str() const
        {
            std::string text = "{\n";
            for (std::size_t i = 0; i < members_.size(); ++i)
                text += "  \"" + members_[i].first + "\": " + members_[i].second +
                        (i + 1 < members_.size() ? ",\n" : "\n");
            return text + "}\n";
        }

        operator std::string() const
        {
            return str();
        }

    private:
        std::vector<std::pair<std::string, std::string>> members_;
    };

    ProblemText valid()
    {
        return {};
    }

    /** A bounded-curvature needle through a row of three template holes, R = 1.5. */
    ProblemText boundedThroughATemplate()
    {
        return valid()
            .set("needle", R"({"radius": 1.5, "steering": "bounded_curvature"})")
            .set("ports", R"({"origin": [0.5, 0.5, 0], "u": [1, 0, 0], "v": [0, 1, 0], "spacing": [0.1, 0.1],
                "grid": [3, 1], "direction": "normal"})");
    }

    ProblemText with(const std::string &key, const std::string &rawValue)
    {
        return valid().set(key, rawValue);
    }

    ProblemText without(const std::string &key)
    {
        return valid().drop(key);
    }

    const char *const kTissue = R"({"min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 2.0]})";
    const char *const kSphere = R"({"type": "sphere", "center": [0.25, 0.25, 0.25], "radius": 0.15})";

    /** The valid Example 1 problem the plan and determinism tests solve. */
    std::string example1Small()
    {
        return with("tissue", kTissue);
    }

    // ---------------------------------------------------------------------------------------
    // The bad-input battery
    // ---------------------------------------------------------------------------------------

    struct BadInputCase
    {
        std::string name;     // the test's name
        std::string problem;  // the problem file's text
        std::string expect;   // what the single stderr line must contain (names the field)

        friend void PrintTo(const BadInputCase &c, std::ostream *os)
        {
            *os << c.name;
        }
    };

    std::vector<BadInputCase> badInputCases()
    {
        const std::string p = valid();
        return {
            // Malformed JSON: the line names the file and says so.
            {"TruncatedJson", p.substr(0, p.find("[0.4")), "malformed JSON"},
            {"TrailingComma", with("search", R"({"rotation_samples": 36,})"), "malformed JSON"},
            {"EmptyFile", "", "malformed JSON"},
            // Found by the fuzzer: a key holding a newline, in a syntax error's path.
            {"NewlineKeyInASyntaxError", R"({"\ne[[.2e[[{"4{")", "malformed JSON at '\\ne[[.2e[[{'"},
            {"NotJsonAtAll", "needle radius 1.5\n", "malformed JSON"},
            // A NUL byte ended nlohmann's input: what followed was dropped unread.
            {"GarbageAfterANulByte", p + std::string(1, '\0') + "this is not json {{{",
             "malformed JSON: a NUL byte at offset " + std::to_string(p.size())},
            {"TopLevelNotAnObject", "[1.5, [[0.3, 0.65, 1.5]]]\n", "malformed JSON"},

            // Missing required fields.
            {"MissingNeedle", without("needle"), "missing field 'needle'"},
            {"MissingNeedleRadius", with("needle", "{}"), "missing field 'needle.radius'"},
            {"MissingTargets", without("targets"), "missing field 'targets'"},
            {"MissingPorts", without("ports"), "missing field 'ports'"},
            {"MissingPortsX", with("ports", R"({"y": [0.0, 1.0], "z": 0.0, "grid": [5, 5]})"),
             "missing field 'ports.x'"},
            {"MissingPortsGrid", with("ports", R"({"x": [0.0, 1.0], "y": [0.0, 1.0], "z": 0.0})"),
             "missing field 'ports.grid'"},
            {"MissingSearch", without("search"), "missing field 'search'"},
            {"MissingRotationSamples", with("search", R"({"reachability_filter": true})"),
             "missing field 'search.rotation_samples'"},
            {"MissingObstacleType", with("obstacles", R"([{"center": [0.5, 0.5, 0.5], "radius": 0.1}])"),
             "missing field 'obstacles[0].type'"},
            {"MissingTissueMax", with("tissue", R"({"min": [0.0, 0.0, 0.0]})"), "missing field 'tissue.max'"},

            // Unknown fields: a typo never passes silently.
            {"UnknownTopLevelField", with("obstacle", "[]"), "unknown field 'obstacle'"},
            {"TypoInNeedleRadius", with("needle", R"({"radus": 1.5})"), "unknown field 'needle.radus'"},
            {"UnknownFieldInPorts", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [5, 5], "nz": 1})"),
             "unknown field 'ports.nz'"},
            {"UnknownFieldInSearch", with("search", R"({"rotation_samples": 36, "reachability": false})"),
             "unknown field 'search.reachability'"},
            {"UnknownFieldInSphere",
             with("obstacles", R"([{"type": "sphere", "centre": [0.5, 0.5, 0.5], "radius": 0.1}])"),
             "unknown field 'obstacles[0].centre'"},
            {"UnknownFieldInTissue", with("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 2], "margin": 0.1})"),
             "unknown field 'tissue.margin'"},
            {"UnknownFieldInReference", with("reference", R"({"source": "paper", "publisher": "IEEE"})"),
             "unknown field 'reference.publisher'"},
            {"UnknownFieldWithNewlineInName", with("needle", R"({"radius": 1.5, "rad\nius": 1.5})"),
             "unknown field 'needle.rad"},

            // Wrong types.
            {"RadiusString", with("needle", R"({"radius": "1.5"})"), "field 'needle.radius'"},
            {"RadiusBool", with("needle", R"({"radius": true})"), "field 'needle.radius'"},
            {"RadiusNull", with("needle", R"({"radius": null})"), "field 'needle.radius'"},
            {"NeedleNotAnObject", with("needle", "1.5"), "field 'needle'"},
            {"SteeringUnknown", with("needle", R"({"radius": 1.5, "steering": "duty_cycled"})"),
             "field 'needle.steering'"},
            {"SteeringNotAString", with("needle", R"({"radius": 1.5, "steering": 0})"), "field 'needle.steering'"},
            {"SteeringBoundedWithIntermediateTurns",
             with("needle", R"({"radius": 1.5, "steering": "bounded_curvature"})")
                 .set("search", R"({"rotation_samples": 36, "intermediate_turns": 1})"),
             "needle.steering"},
            {"TargetsNotAnArray", with("targets", R"("first")"), "field 'targets': must be an array"},
            {"TargetsObjectNotMarkups", with("targets", R"({"first": [0.3, 0.65, 1.5]})"),
             "unknown field 'targets.first'"},
            {"TargetsMarkupsMissing", with("targets", R"({"markups": "no_such.mrk.json"})"),
             "field 'targets.markups': markups file '"},
            {"TargetWithTwoCoordinates", with("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3]])"), "field 'targets[1]"},
            {"TargetWithFourCoordinates", with("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 1.4, 1.0]])"),
             "field 'targets[1]"},
            {"TargetCoordinateString", with("targets", R"([[0.3, "0.65", 1.5]])"), "field 'targets[0]"},
            {"PortsZString", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": "0", "grid": [5, 5]})"),
             "field 'ports.z'"},
            // A template's axes count only by their direction, yet their numbers are a file's too.
            {"TemplateAxisBeyondTheMagnitude",
             with("ports", R"({"origin": [0.5, 0.5, 0], "u": [1e308, 0, 0], "v": [0, 1, 0], "spacing": [0.1, 0.1],
                              "grid": [3, 1]})"),
             "field 'ports.u[0]': must be within +-1e+12, not 1e+308"},
            {"GridOfFloats", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [41.5, 41]})"),
             "field 'ports.grid[0]'"},
            {"GridWithOneEntry", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [5]})"),
             "field 'ports.grid'"},
            {"RotationSamplesFloat", with("search", R"({"rotation_samples": 36.5})"),
             "field 'search.rotation_samples'"},
            {"ReachabilityFilterString", with("search", R"({"rotation_samples": 36, "reachability_filter": "yes"})"),
             "field 'search.reachability_filter'"},
            {"ReachabilityFilterNumber", with("search", R"({"rotation_samples": 36, "reachability_filter": 1})"),
             "field 'search.reachability_filter'"},
            {"ObstaclesNotAnArray", with("obstacles", kSphere), "field 'obstacles'"},
            {"ReferenceTissueDamageString", with("reference", R"({"tissue_damage": "3.04"})"),
             "field 'reference.tissue_damage'"},

            // Numbers a double cannot hold.
            {"RadiusOverflowsToInfinity", with("needle", R"({"radius": 1e999})"), "field 'needle.radius'"},
            {"TargetCoordinateOverflows", with("targets", R"([[0.3, 0.65, -1e999]])"), "field 'targets[0]"},

            // Values out of range.
            {"RadiusZero", with("needle", R"({"radius": 0})"), "field 'needle.radius'"},
            {"RadiusNegative", with("needle", R"({"radius": -1.5})"), "field 'needle.radius'"},
            {"TargetsEmpty", with("targets", "[]"), "field 'targets'"},
            {"CoincidentTargets", with("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.3, 0.65, 1.5]])"),
             "field 'targets[2]"},
            {"TargetOutsideTissue",
             valid().set("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 2.5]])").set("tissue", kTissue),
             "field 'targets[1]"},
            {"TargetOnSkinPlane", with("targets", R"([[0.3, 0.65, 1.5], [0.4, 0.3, 0.0]])"), "field 'targets[1]"},
            {"TargetBelowSkin", with("targets", R"([[0.3, 0.65, -0.5]])"), "field 'targets[0]"},
            {"PortRangeInverted", with("ports", R"({"x": [1.0, 0.0], "y": [0, 1], "z": 0, "grid": [5, 5]})"),
             "field 'ports.x'"},
            {"EmptyPortRangeWithManyPorts", with("ports", R"({"x": [0.5, 0.5], "y": [0, 1], "z": 0, "grid": [5, 5]})"),
             "field 'ports.grid[0]'"},
            {"CountOneWithWideRange", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [5, 1]})"),
             "field 'ports.grid[1]'"},
            {"GridCountZero", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [0, 5]})"),
             "field 'ports.grid[0]'"},
            {"TooManyPorts", with("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [1001, 1000]})"),
             "field 'ports.grid'"},
            {"RotationSamplesZero", with("search", R"({"rotation_samples": 0})"), "field 'search.rotation_samples'"},
            {"OrderSearchUnknown", with("search", R"({"rotation_samples": 12, "order_search": "greedy"})"),
             "field 'search.order_search'"},
            {"OrderSearchWithANewline", with("search", R"({"rotation_samples": 12, "order_search": "br\nch"})"),
             "field 'search.order_search'"},
            {"OrderSearchNumber", with("search", R"({"rotation_samples": 12, "order_search": 2})"),
             "field 'search.order_search'"},
            {"ExhaustiveNineTargets",
             valid()
                 .set(
                     "targets",
                     R"([[0.10, 0.20, 1.00], [0.15, 0.24, 1.03], [0.20, 0.28, 1.06], [0.25, 0.32, 1.09], [0.30, 0.36, 1.12], [0.35, 0.40, 1.15], [0.40, 0.44, 1.18], [0.45, 0.48, 1.21], [0.50, 0.52, 1.24]])")
                 .set("search", R"({"rotation_samples": 12, "order_search": "exhaustive"})"),
             "field 'search.order_search'"},
            {"BranchAndBoundElevenTargets",
             valid()
                 .set(
                     "targets",
                     R"([[0.10, 0.20, 1.00], [0.15, 0.24, 1.03], [0.20, 0.28, 1.06], [0.25, 0.32, 1.09], [0.30, 0.36, 1.12], [0.35, 0.40, 1.15], [0.40, 0.44, 1.18], [0.45, 0.48, 1.21], [0.50, 0.52, 1.24], [0.55, 0.56, 1.27], [0.60, 0.60, 1.30]])")
                 .set("search", R"({"rotation_samples": 12, "order_search": "branch_and_bound"})"),
             "field 'search.order_search'"},
            {"SeventeenTargets",
             with(
                 "targets",
                 R"([[0.10, 0.20, 1.00], [0.15, 0.24, 1.03], [0.20, 0.28, 1.06], [0.25, 0.32, 1.09], [0.30, 0.36, 1.12], [0.35, 0.40, 1.15], [0.40, 0.44, 1.18], [0.45, 0.48, 1.21], [0.50, 0.52, 1.24], [0.55, 0.56, 1.27], [0.60, 0.60, 1.30], [0.65, 0.64, 1.33], [0.70, 0.68, 1.36], [0.75, 0.72, 1.39], [0.80, 0.76, 1.42], [0.85, 0.80, 1.45], [0.90, 0.84, 1.48]])"),
             "field 'targets'"},
            {"IntermediateTurnsTooMany", with("search", R"({"rotation_samples": 12, "intermediate_turns": 4})"),
             "field 'search.intermediate_turns'"},
            {"IntermediateTurnsNegative", with("search", R"({"rotation_samples": 12, "intermediate_turns": -1})"),
             "field 'search.intermediate_turns'"},
            {"IntermediateTurnsString", with("search", R"({"rotation_samples": 12, "intermediate_turns": "one"})"),
             "field 'search.intermediate_turns'"},
            {"IntermediateGridZero", with("search", R"({"rotation_samples": 12, "intermediate_grid": 0})"),
             "field 'search.intermediate_grid'"},
            {"IntermediateRotationsZero", with("search", R"({"rotation_samples": 12, "intermediate_rotations": 0})"),
             "field 'search.intermediate_rotations'"},
            {"MaxPuncturesZero", with("search", R"({"rotation_samples": 12, "max_punctures": 0})"),
             "field 'search.max_punctures'"},
            {"IntermediateDepthAboveTheSkin",
             with("search", R"({"rotation_samples": 12, "intermediate_depths": [0.5, -0.5]})"),
             "field 'search.intermediate_depths[1]'"},
            {"IntermediateDepthsEmpty", with("search", R"({"rotation_samples": 12, "intermediate_depths": []})"),
             "field 'search.intermediate_depths'"},
            {"IntermediateTurnsTooMuchWork",
             with("search", R"({"rotation_samples": 12, "intermediate_turns": 3, "intermediate_grid": 50})"),
             "field 'search.intermediate_turns'"},
            {"BeamWidthZero", with("search", R"({"rotation_samples": 12, "beam_width": 0})"),
             "field 'search.beam_width'"},
            {"BeamWidthFloat", with("search", R"({"rotation_samples": 12, "beam_width": 2.5})"),
             "field 'search.beam_width'"},
            {"RotationSamplesNegative", with("search", R"({"rotation_samples": -36})"),
             "field 'search.rotation_samples'"},
            {"SearchTooLarge",
             valid()
                 .set("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [1000, 1000]})")
                 .set("search", R"({"rotation_samples": 1000})"),
             "field 'search.rotation_samples'"},

            // Obstacles and the tissue box.
            {"SphereNegativeRadius",
             with("obstacles", R"([{"type": "sphere", "center": [0.25, 0.25, 0.25], "radius": -0.15}])"),
             "field 'obstacles[0].radius'"},
            {"TargetInsideSphere",
             with("obstacles", R"([{"type": "sphere", "center": [0.4, 0.3, 1.4], "radius": 0.05}])"),
             "field 'targets[1]"},
            {"UnknownObstacleType", with("obstacles", R"([{"type": "cylinder", "radius": 0.1}])"),
             "field 'obstacles[0].type'"},
            {"BoxMinNotBelowMax",
             with("obstacles", R"([{"type": "box", "min": [0.1, 0.1, 0.3], "max": [0.2, 0.2, 0.2]}])"),
             "field 'obstacles[0]'"},
            {"BoxWithoutMax", with("obstacles", R"([{"type": "box", "min": [0.1, 0.1, 0.1]}])"),
             "field 'obstacles[0].max'"},
            {"BoxWithARadius",
             with("obstacles", R"([{"type": "box", "min": [0, 0, 0.1], "max": [1, 1, 0.2], "radius": 1}])"),
             "field 'obstacles[0].radius'"},
            {"BoxHoldingATarget",
             with("obstacles", R"([{"type": "box", "min": [0.2, 0.2, 1.0], "max": [0.5, 0.5, 1.45]}])"),
             "field 'targets[1]"},
            {"MissingMeshFileAfterASphere",
             with("obstacles", std::string("[") + kSphere + R"(, {"type": "mesh", "file": "liver.stl"}])"),
             "field 'obstacles[1].file'"},
            {"MeshFileUnreadable",
             with("obstacles", std::string(R"([{"type": "mesh", "file": ")") + NEEDLEPLAN_SOURCE_DIR +
                                   R"(/tests/data/not_a_mesh.stl"}])"),
             "field 'obstacles[0].file': mesh file '"},
            {"MeshFileOpenSurface",
             with("obstacles", std::string(R"([{"type": "mesh", "file": ")") + NEEDLEPLAN_SOURCE_DIR +
                                   R"(/tests/data/open_cube.obj"}])"),
             "open_cube.obj': is not a closed surface"},
            {"MeshHoldingATarget",
             with("obstacles", std::string(R"([{"type": "mesh", "file": ")") + NEEDLEPLAN_SOURCE_DIR +
                                   R"(/tests/data/cube_around_target2.obj"}])"),
             "field 'targets[1] (0.4, 0.3, 1.4)': lies inside obstacles[0]"},
            {"MeshFileNotAString", with("obstacles", R"([{"type": "mesh", "file": 3}])"), "field 'obstacles[0].file'"},
            {"MeshFileEmpty", with("obstacles", R"([{"type": "mesh", "file": ""}])"), "field 'obstacles[0].file'"},
            {"MeshWithoutFile", with("obstacles", R"([{"type": "mesh"}])"), "field 'obstacles[0].file'"},
            {"NegativeNeedleDiameter", with("needle", R"({"radius": 1.5, "diameter": -0.1})"),
             "field 'needle.diameter'"},
            {"NeedleDiameterNotANumber", with("needle", R"({"radius": 1.5, "diameter": "thin"})"),
             "field 'needle.diameter'"},
            {"UnknownLimit", with("limits", R"({"max_arc_angle": 90})"), "unknown field 'limits.max_arc_angle'"},
            {"NegativeLimit", with("limits", R"({"max_depth": -1})"), "field 'limits.max_depth'"},
            {"EntryAngleAbove180", with("limits", R"({"max_entry_angle_deg": 200})"),
             "field 'limits.max_entry_angle_deg'"},
            {"FractionalSpinLimit", with("limits", R"({"max_spins": 1.5})"), "field 'limits.max_spins'"},
            {"LimitsNotAnObject", with("limits", "[1, 2]"), "field 'limits'"},
            {"DuplicateTopLevelKey", valid().set("needle", R"({"radius": 1.5}, "needle": {"radius": 2.0})"),
             "field 'needle': appears twice"},
            {"DuplicateNestedKey", with("needle", R"({"radius": 1.5, "radius": 2.0})"),
             "field 'needle.radius': appears twice"},
            {"TinyCollisionTolerance", with("search", R"({"rotation_samples": 11, "collision_tolerance": 1e-9})"),
             "field 'search.collision_tolerance'"},
            {"ZeroCollisionTolerance", with("search", R"({"rotation_samples": 11, "collision_tolerance": 0})"),
             "field 'search.collision_tolerance'"},
            {"HugeCollisionTolerance", with("search", R"({"rotation_samples": 11, "collision_tolerance": 1})"),
             "field 'search.collision_tolerance'"},
            {"TissueMinNotBelowMax", with("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 0]})"), "field 'tissue'"},

            // The display-only reference block is still checked.
            {"ReferenceOrderNotATargetNumber", with("reference", R"({"order": [1e300, 1, 3]})"),
             "field 'reference.order[0]'"},
        };
    }

    class BadInput : public ::testing::TestWithParam<BadInputCase>
    {
    };

    TEST_P(BadInput, OneLineNamingTheFieldAndExitOne)
    {
        const BadInputCase &c = GetParam();
        const fs::path problem = writeProblem(c.problem);
        const fs::path plan = freshPath("plan.json");
        const fs::path map = freshPath("map.csv");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string(), "--map", map.string()});
        const std::string context = "problem text:\n" + c.problem + "\n" + describe(run);

        EXPECT_EQ(run.exitCode, 1) << context;
        expectOneLine(run.err, context);
        const std::string prefix = "needleplan: error: " + problem.string() + ": ";
        EXPECT_EQ(run.err.rfind(prefix, 0), 0u) << "the line must start with '" << prefix << "'\n" << context;
        EXPECT_NE(run.err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in stderr\n"
                                                             << context;
        EXPECT_FALSE(hasNonFinite(run.out)) << context;
        EXPECT_FALSE(hasNonFinite(run.err)) << context;
        if (const auto text = readFile(plan))
        {
            EXPECT_FALSE(hasNonFinite(*text)) << "plan file:\n" << *text << "\n" << context;
        }
        if (const auto text = readFile(map))
        {
            EXPECT_FALSE(hasNonFinite(*text)) << "map file:\n" << *text << "\n" << context;
        }
    }

    INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(badInputCases()),
                             [](const ::testing::TestParamInfo<BadInputCase> &info) { return info.param.name; });

    // ---------------------------------------------------------------------------------------
    // Usage errors
    // ---------------------------------------------------------------------------------------

    struct UsageCase
    {
        std::string name;
        std::vector<std::string> args;  // "{problem}" stands for a valid problem file, "{missing}" for none
        std::string expect;             // what stderr must contain ("{missing}" likewise)

        friend void PrintTo(const UsageCase &c, std::ostream *os)
        {
            *os << c.name;
        }
    };

    class UsageError : public ::testing::TestWithParam<UsageCase>
    {
    };

    TEST_P(UsageError, ExitOneWithAMessageOnStderr)
    {
        const UsageCase &c = GetParam();
        const std::string problem = writeProblem(example1Small()).string();
        const std::string missing = (scratchDir() / "no-such-dir" / "problem.json").string();
        auto substitute = [&](std::string s) {
            if (s == "{problem}")
                return problem;
            const auto at = s.find("{missing}");
            return at == std::string::npos ? s : s.replace(at, 9, missing);
        };
        std::vector<std::string> args;
        for (const std::string &a : c.args)
            args.push_back(substitute(a));
        const std::string expect = substitute(c.expect);

        const CliRun run = runCli(args);
        EXPECT_EQ(run.exitCode, 1) << describe(run);
        EXPECT_NE(run.err.find(expect), std::string::npos) << "expected '" << expect << "' in stderr\n"
                                                           << describe(run);
        EXPECT_TRUE(run.out.empty()) << "a usage error writes nothing on stdout\n" << describe(run);
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line on stderr\n" << describe(run);
        EXPECT_EQ(run.err.rfind("needleplan: error: ", 0), 0u) << describe(run);
    }

    INSTANTIATE_TEST_SUITE_P(
        Cli, UsageError,
        ::testing::Values(
            UsageCase{"NoArguments", {}, "usage: needleplan plan"},
            UsageCase{"UnknownCommand", {"solve", "{problem}"}, "unknown command 'solve'"},
            UsageCase{"MissingProblemPath", {"plan"}, "problem file"},
            UsageCase{"NonexistentProblemFile", {"plan", "{missing}"}, "{missing}"},
            UsageCase{"NegativeThreads", {"plan", "{problem}", "--threads", "-1"}, "--threads"},
            UsageCase{"NonNumericThreads", {"plan", "{problem}", "--threads", "abc"}, "--threads"},
            UsageCase{"ParetoTooHigh", {"plan", "{problem}", "--pareto", "4"}, "--pareto"},
            UsageCase{"ParetoNotANumber", {"plan", "{problem}", "--pareto", "all"}, "pareto"},
            UsageCase{"AnOptionForTheOutputFile",
                      {"plan", "{problem}", "-o", "--quiet"},
                      "--output needs a file name, not the option '--quiet'"},
            UsageCase{"AnEmptyOutputFile", {"plan", "{problem}", "-o", ""}, "--output needs a name, not an empty one"},
            UsageCase{"AnEmptyMapFile", {"plan", "{problem}", "--map", ""}, "--map needs a name, not an empty one"},
            UsageCase{"AnEmptySlicerDirectory",
                      {"plan", "{problem}", "--slicer", ""},
                      "--slicer needs a name, not an empty one"}),
        [](const ::testing::TestParamInfo<UsageCase> &info) { return info.param.name; });

    TEST(CliErrors, AFileNameWithANewlineStillGivesOneLine)
    {
        const fs::path directory = freshPath("new\nline");
        fs::create_directories(directory);
        const fs::path problem = directory / "p.json";
        writeFile(problem, R"({"needle": 1})");
        const CliRun bad = runCli({"plan", problem.string(), "--quiet"});
        EXPECT_EQ(bad.exitCode, 1) << describe(bad);
        EXPECT_NE(bad.err.find("new\\nline/p.json: field 'needle': must be an object"), std::string::npos)
            << describe(bad);
        EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << describe(bad);
        const CliRun unwritable = runCli({"plan", writeProblem(example1Small()).string(), "--quiet", "-o",
                                          (directory / "no\nsuch" / "p.json").string()});
        EXPECT_EQ(unwritable.exitCode, 1) << describe(unwritable);
        EXPECT_NE(unwritable.err.find("no\\nsuch/p.json: cannot write the plan file"), std::string::npos)
            << describe(unwritable);
        EXPECT_EQ(std::count(unwritable.err.begin(), unwritable.err.end(), '\n'), 1) << describe(unwritable);
    }

    TEST(CliOutput, AFullDiskIsAnErrorForEveryOutputFileEvenAShortOne)
    {
        // /dev/full takes the open and refuses the write: a short file fails only at its flush.
        if (!fs::exists("/dev/full"))
            GTEST_SKIP() << "no /dev/full";
        const std::string problem = writeProblem(example1Small()).string();
        for (const auto &[option, what] :
             std::vector<std::pair<std::string, std::string>>{{"-o", "cannot write the plan file"},
                                                              {"--map", "cannot write the damage map"},
                                                              {"--path", "cannot write the tip path"}})
        {
            const CliRun run = runCli({"plan", problem, option, "/dev/full", "--quiet"});
            EXPECT_EQ(run.exitCode, 1) << option << "\n" << describe(run);
            EXPECT_NE(run.err.find("/dev/full: " + what), std::string::npos) << option << "\n" << describe(run);
            EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << option << "\n" << describe(run);
        }
    }

    TEST(CliUsage, EachRowOfTheParetoTableIsCheckedAgainstTheWorkLimitBeforeAnyIsSolved)
    {
        // 3 targets, 11 x 11 ports, 31 rotations: three intermediate turns would try about 2.05e9
        // arcs towards waypoints, beyond the limit of 2e9 a problem file asking for them meets.
        const fs::path problem = writeProblem(
            R"({"needle": {"radius": 1.5}, "targets": [[0.3, 0.65, 1.5], [0.4, 0.3, 1.4], [0.1, 0.5, 1.6]],
                "ports": {"x": [0.0, 1.0], "y": [0.0, 1.0], "z": 0.0, "grid": [11, 11]},
                "search": {"rotation_samples": 31}, "tissue": {"min": [0, 0, 0], "max": [1, 1, 2]}})");
        const CliRun run = runCli({"plan", problem.string(), "--pareto", "3", "--quiet"});
        EXPECT_EQ(run.exitCode, 1) << describe(run);
        EXPECT_EQ(run.err.rfind("needleplan: error: --pareto 3: with 3 intermediate turns, field "
                                "'search.intermediate_turns': the search would try about ",
                                0),
                  0u)
            << describe(run);
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << describe(run);
        EXPECT_TRUE(run.out.empty()) << describe(run);
    }

    // ---------------------------------------------------------------------------------------
    // A valid problem with no plan
    // ---------------------------------------------------------------------------------------

    TEST(CliInfeasible, ExitTwoWithAReasonAndAnEmptyMap)
    {
        // R = 0.1: the target at z = 5 is farther than 2R from every port of a 3 x 3 grid.
        const fs::path problem = writeProblem(valid()
                                                  .set("needle", R"({"radius": 0.1})")
                                                  .set("targets", R"([[0.5, 0.5, 5.0]])")
                                                  .set("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [3, 3]})")
                                                  .set("search", R"({"rotation_samples": 8})"));
        const fs::path plan = freshPath("plan.json");
        const fs::path map = freshPath("map.csv");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string(), "--map", map.string()});

        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_NE(toLower(run.out).find("no plan"), std::string::npos) << describe(run);
        EXPECT_FALSE(hasNonFinite(run.out)) << describe(run);

        const auto planText = readFile(plan);
        ASSERT_TRUE(planText) << "no plan file written\n" << describe(run);
        const auto doc = parseJson(*planText);
        ASSERT_TRUE(doc) << "the plan file is not JSON:\n" << *planText;
        ASSERT_TRUE(doc->is_object()) << *planText;
        EXPECT_EQ(doc->value("feasible", true), false) << *planText;
        ASSERT_TRUE(doc->contains("reason") && (*doc)["reason"].is_string()) << *planText;
        EXPECT_FALSE((*doc)["reason"].get<std::string>().empty()) << *planText;
        EXPECT_FALSE(hasNonFinite(*planText)) << *planText;

        const auto mapText = readFile(map);
        ASSERT_TRUE(mapText) << "no map file written\n" << describe(run);
        for (const auto &row : checkMapCsv(*mapText, 9))
            for (std::size_t c = 4; c < row.size(); ++c)
                EXPECT_TRUE(row[c].empty()) << "no damage can be reached, yet a cell holds '" << row[c] << "'";
    }

    /** A valid problem with no plan, and what the reason must say. */
    struct InfeasibleCase
    {
        std::string name;
        std::string problem;
        std::string reasonMentions;

        friend void PrintTo(const InfeasibleCase &c, std::ostream *os)
        {
            *os << c.name;
        }
    };

    class Infeasible : public ::testing::TestWithParam<InfeasibleCase>
    {
    };

    TEST_P(Infeasible, ExitTwoWithAOneSentenceReason)
    {
        const InfeasibleCase &c = GetParam();
        const fs::path problem = writeProblem(c.problem);
        const fs::path plan = freshPath("plan.json");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string(), "--quiet"});
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        const auto planText = readFile(plan);
        ASSERT_TRUE(planText) << describe(run);
        const auto doc = parseJson(*planText);
        ASSERT_TRUE(doc && doc->is_object()) << *planText;
        EXPECT_EQ(doc->value("feasible", true), false);
        const std::string reason = doc->value("reason", std::string());
        EXPECT_NE(reason.find(c.reasonMentions), std::string::npos) << reason;
        EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
        EXPECT_FALSE(hasNonFinite(*planText)) << *planText;
        EXPECT_FALSE(hasNonFinite(run.out)) << run.out;
    }

    INSTANTIATE_TEST_SUITE_P(
        Cli, Infeasible,
        ::testing::Values(
            InfeasibleCase{"ABoxOverThePortRegion",
                           with("obstacles", R"([{"type": "box", "min": [-1, -1, -0.1], "max": [2, 2, 0.05]}])"),
                           "every candidate port lies in an obstacle"},
            InfeasibleCase{"ASphereOverThePortRegion",
                           valid()
                               .set("ports", R"({"x": [0.4, 0.6], "y": [0.4, 0.6], "z": 0, "grid": [3, 3]})")
                               .set("obstacles", R"([{"type": "sphere", "center": [0.5, 0.5, 0], "radius": 0.2}])"),
                           "a sphere obstacle"},
            InfeasibleCase{"PortsOutsideTheTissue",
                           valid()
                               .set("ports", R"({"x": [2, 3], "y": [2, 3], "z": 0, "grid": [2, 2]})")
                               .set("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 2]})"),
                           "outside the tissue"},
            InfeasibleCase{"AWallAcrossTheTissue",
                           valid()
                               .set("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 2]})")
                               .set("obstacles", R"([{"type": "box", "min": [-1, -1, 0.5], "max": [2, 2, 0.6]}])"),
                           "touches an obstacle"},
            InfeasibleCase{"TargetsBeyondTwoRadii",
                           valid().set("needle", R"({"radius": 0.1})").set("targets", R"([[0.5, 0.5, 5.0]])"),
                           "farther than 2R"},
            InfeasibleCase{"ATargetExactlyTwoRadiiStraightBelowThePort",
                           valid()
                               .set("ports", R"({"x": [0.5, 0.5], "y": [0.5, 0.5], "z": 0, "grid": [1, 1]})")
                               .set("targets", R"([[0.5, 0.5, 3.0]])"),
                           "or exactly 2R straight below it"},
            InfeasibleCase{"ATargetInsideTheHornTorusOfATemplatesHeading",
                           boundedThroughATemplate().set("targets", R"([[0.8, 0.5, 0.1]])"),
                           "inside the horn torus about the template's heading"},
            // Bounded curvature reaches beyond 2R: here every path from the heading leaves the tissue.
            InfeasibleCase{"AFarTargetBeyondABoundedNeedlesTissueIsNotCalledOutOfReach",
                           boundedThroughATemplate()
                               .set("targets", R"([[5.0, 0.5, 0.5]])")
                               .set("tissue", R"({"min": [-1, -1, 0], "max": [6, 2, 1]})"),
                           "leaves the tissue"},
            // A free heading: bounded curvature reaches a target 5R deep straight; a wall blocks it.
            InfeasibleCase{"AFarTargetBehindAWallWithAFreeBoundedHeadingIsBlockedNotOutOfReach",
                           valid()
                               .set("needle", R"({"radius": 0.3, "steering": "bounded_curvature"})")
                               .set("targets", R"([[0.5, 0.5, 1.5]])")
                               .set("obstacles", R"([{"type": "box", "min": [-5, -5, 0.5], "max": [6, 6, 0.6]}])"),
                           "touches an obstacle"},
            // With intermediate turns a first arc aimed at a waypoint reaches beyond 2R.
            InfeasibleCase{"AFarTargetBehindASphereWithIntermediateTurnsIsBlockedNotOutOfReach",
                           valid()
                               .set("needle", R"({"radius": 1.0})")
                               .set("targets", R"([[0.5, 0.5, 2.6]])")
                               .set("ports", R"({"x": [0.4, 0.6], "y": [0.4, 0.6], "z": 0.0, "grid": [3, 3]})")
                               .set("obstacles", R"([{"type": "sphere", "center": [0.5, 0.5, 2.0], "radius": 0.45}])")
                               .set("search", R"({"rotation_samples": 91, "intermediate_turns": 1})"),
                           "touches an obstacle"}),
        [](const ::testing::TestParamInfo<InfeasibleCase> &info) { return info.param.name; });

    // ---------------------------------------------------------------------------------------
    // A valid problem with a plan
    // ---------------------------------------------------------------------------------------

    /** Runs the CLI on \e problem with the given extra arguments, writing a plan and a map. */
    struct SolvedFiles
    {
        CliRun run;
        fs::path plan, map;
    };

    SolvedFiles solve(const fs::path &problem, const std::vector<std::string> &extra)
    {
        SolvedFiles s;
        s.plan = freshPath("plan.json");
        s.map = freshPath("map.csv");
        std::vector<std::string> args{"plan", problem.string(), "-o", s.plan.string(), "--map", s.map.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        s.run = runCli(args);
        return s;
    }

    TEST(CliPlan, Example1SmallGridGivesAFinitePlanThatReplays)
    {
        const fs::path problem = writeProblem(example1Small());
        const SolvedFiles s = solve(problem, {"--quiet"});

        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        EXPECT_TRUE(s.run.err.empty()) << "--quiet: nothing on stderr\n" << describe(s.run);
        EXPECT_FALSE(hasNonFinite(s.run.out)) << describe(s.run);
        // Both plans are printed: the paper's pattern beside Table I, then the tree of arcs.
        EXPECT_NE(s.run.out.find("total tissue damage"), std::string::npos) << s.run.out;
        EXPECT_NE(s.run.out.find("Tree of arcs"), std::string::npos) << s.run.out;

        const auto planText = readFile(s.plan);
        ASSERT_TRUE(planText) << "no plan file written\n" << describe(s.run);
        const auto doc = parseJson(*planText);
        ASSERT_TRUE(doc) << "the plan file is not JSON:\n" << *planText;
        ASSERT_TRUE(doc->is_object()) << *planText;
        EXPECT_EQ(doc->value("feasible", false), true) << *planText;
        for (const char *key : {"radius", "port", "insertion_direction", "bevel_direction", "order", "steps",
                                "tissue_damage", "retraction_length", "turns", "punctures"})
            EXPECT_TRUE(doc->contains(key)) << "missing '" << key << "':\n" << *planText;
        expectAllFinite(*doc);
        EXPECT_FALSE(hasNonFinite(*planText)) << *planText;
        if (doc->contains("order") && (*doc)["order"].is_array())
        {
            std::vector<int> order;
            for (const json &t : (*doc)["order"])
                order.push_back(t.is_number_integer() ? t.get<int>() : 0);
            std::sort(order.begin(), order.end());
            EXPECT_EQ(order, (std::vector<int>{1, 2, 3})) << "order must be a permutation of the targets";
        }

        const auto mapText = readFile(s.map);
        ASSERT_TRUE(mapText) << "no map file written\n" << describe(s.run);
        checkMapCsv(*mapText, 25);

        const replay::World world = replay::worldFromProblemFile(problem.string());
        const replay::Report report = replay::replayPlanFile(s.plan.string(), world);
        EXPECT_TRUE(report.ok) << report.summary();
    }

    TEST(CliPlan, RefinementPrintsItsCertificateBesideThePlan)
    {
        // With search.refine the summary gives the certificate's bound and the gap to it; the
        // plan file is the refined plan and replays.
        const fs::path problem =
            writeProblem(with("tissue", kTissue).set("search", R"({"rotation_samples": 36, "refine": true})"));
        const SolvedFiles s = solve(problem, {"--quiet"});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        EXPECT_NE(s.run.out.find("Continuous refinement"), std::string::npos) << s.run.out;
        EXPECT_NE(s.run.out.find("certificate: no plan from the port rectangle"), std::string::npos) << s.run.out;
        EXPECT_NE(s.run.out.find("% of the continuous optimum"), std::string::npos) << s.run.out;
        EXPECT_FALSE(hasNonFinite(s.run.out)) << s.run.out;
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
    }

    TEST(CliPlan, ATenTargetSeedCloudIsPlannedByTheBeamSearchAndReplays)
    {
        // examples/seed_cloud_10.json on a coarser grid: ten targets go to the beam search.
        std::ifstream in(std::string(NEEDLEPLAN_SOURCE_DIR) + "/examples/seed_cloud_10.json");
        json doc = json::parse(in);
        doc["ports"]["grid"] = {4, 4};
        doc["search"]["rotation_samples"] = 24;
        doc["search"]["beam_width"] = 128;
        const fs::path problem = writeProblem(doc.dump());
        const SolvedFiles s = solve(problem, {"--quiet"});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        EXPECT_NE(s.run.out.find("beam search"), std::string::npos) << s.run.out;
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
        const auto plan = parseJson(*readFile(s.plan));
        ASSERT_TRUE(plan && plan->contains("order"));
        std::vector<int> order = (*plan)["order"].get<std::vector<int>>();
        std::sort(order.begin(), order.end());
        EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
        EXPECT_EQ((*plan)["punctures"], 1);
    }

    TEST(CliPlan, TheRingOfSpheresNeedsAnIntermediateTurnAndTheParetoTableSaysSo)
    {
        const fs::path problem = fs::path(NEEDLEPLAN_SOURCE_DIR) / "examples" / "ring_of_spheres.json";
        const SolvedFiles s = solve(problem, {"--quiet", "--pareto", "1"});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        EXPECT_NE(s.run.out.find("(to a turn)"), std::string::npos) << s.run.out;
        ASSERT_NE(s.run.out.find("Intermediate turns against tissue damage"), std::string::npos) << s.run.out;
        const std::string zero = paretoRow(s.run.out, 0), one = paretoRow(s.run.out, 1);
        EXPECT_NE(zero.find("no plan"), std::string::npos) << s.run.out;
        EXPECT_EQ(one.find("no plan"), std::string::npos) << s.run.out;
        EXPECT_FALSE(hasNonFinite(s.run.out));
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
    }

    TEST(CliPlan, TheParetoTableSaysHowManyPuncturesARowTakes)
    {
        // Two punctures reach the far target without a turn; with one turn a single puncture
        // reaches all three, for more damage: fewest punctures come first.
        const fs::path problem = writeProblem(R"({"needle": {"radius": 1.5},
            "targets": [[0.0, 0.0, 1.0], [0.3, 0.2, 1.2], [5.0, 0.0, 1.0]],
            "ports": {"x": [0.0, 5.0], "y": [0.0, 0.0], "z": 0.0, "grid": [6, 1]},
            "search": {"rotation_samples": 31, "max_punctures": 2}})");
        const SolvedFiles s = solve(problem, {"--quiet", "--pareto", "1", "--threads", "1"});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        ASSERT_NE(s.run.out.find("Intermediate turns against tissue damage"), std::string::npos) << s.run.out;
        const std::string zero = paretoRow(s.run.out, 0), one = paretoRow(s.run.out, 1);
        EXPECT_NE(zero.find(") and 1 more"), std::string::npos) << s.run.out;
        ASSERT_FALSE(one.empty()) << s.run.out;
        EXPECT_EQ(one.find("more"), std::string::npos) << s.run.out;
        EXPECT_EQ(one.find("no plan"), std::string::npos) << s.run.out;
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
    }

    TEST(CliPlan, ThreadCountDoesNotChangeTheFiles)
    {
        const fs::path problem = writeProblem(example1Small());
        const SolvedFiles one = solve(problem, {"--threads", "1", "--quiet"});
        const SolvedFiles two = solve(problem, {"--threads", "2", "--quiet"});
        ASSERT_EQ(one.run.exitCode, 0) << describe(one.run);
        ASSERT_EQ(two.run.exitCode, 0) << describe(two.run);

        const auto planOne = readFile(one.plan), planTwo = readFile(two.plan);
        const auto mapOne = readFile(one.map), mapTwo = readFile(two.map);
        ASSERT_TRUE(planOne && planTwo && mapOne && mapTwo) << "a plan or map file is missing";
        EXPECT_EQ(*planOne, *planTwo) << "the plan files differ between --threads 1 and --threads 2";
        EXPECT_EQ(*mapOne, *mapTwo) << "the map files differ between --threads 1 and --threads 2";
    }

    // ---------------------------------------------------------------------------------------
    // The sampled tip path (--path PATH.csv), checked without the library
    // ---------------------------------------------------------------------------------------

    const char *const kPathHeader = "step,action,x,y,z,heading_x,heading_y,heading_z,bevel_x,bevel_y,bevel_z";

    struct PathRow
    {
        int step{-1};
        std::string action;
        testing_support::Pose pose;
    };

    /** The rows of a tip path CSV; every numeric cell must be a finite number. */
    std::vector<PathRow> parsePathCsv(const std::string &csv)
    {
        const std::vector<std::string> lines = splitLines(csv);
        EXPECT_FALSE(lines.empty());
        if (lines.empty())
            return {};
        EXPECT_EQ(lines[0], kPathHeader);
        std::vector<PathRow> rows;
        for (std::size_t r = 1; r < lines.size(); ++r)
        {
            const std::vector<std::string> cells = splitCells(lines[r]);
            EXPECT_EQ(cells.size(), 11u) << "row " << r << ": " << lines[r];
            if (cells.size() != 11u)
                continue;
            double v[11];
            for (std::size_t c = 0; c < 11; ++c)
            {
                if (c == 1)
                    continue;
                char *end = nullptr;
                v[c] = std::strtod(cells[c].c_str(), &end);
                EXPECT_TRUE(end != cells[c].c_str() && *end == '\0' && std::isfinite(v[c]))
                    << "row " << r << ", column " << c << ": '" << cells[c] << "'";
            }
            PathRow row;
            row.step = int(v[0]);
            EXPECT_EQ(double(row.step), v[0]) << "row " << r << ": the step is not an integer";
            row.action = cells[1];
            row.pose.p = Eigen::Vector3d(v[2], v[3], v[4]);
            row.pose.t = Eigen::Vector3d(v[5], v[6], v[7]);
            row.pose.b = Eigen::Vector3d(v[8], v[9], v[10]);
            rows.push_back(row);
        }
        return rows;
    }

    Eigen::Vector3d vectorOf(const json &a)
    {
        return Eigen::Vector3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
    }

    /** Plans \e problemFile with --path and checks the CSV against the plan file and the problem,
        by an independent replay of its poses: consecutive points joined by arcs of radius R or
        spins, every target met in the plan's order, the forward arc length the tissue damage. */
    void expectTipPathReplays(const fs::path &problemFile)
    {
        const fs::path path = freshPath("path.csv");
        const SolvedFiles s = solve(problemFile, {"--quiet", "--path", path.string()});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        const auto csv = readFile(path);
        ASSERT_TRUE(csv) << "no path file written\n" << describe(s.run);
        EXPECT_FALSE(hasNonFinite(*csv));
        const std::vector<PathRow> rows = parsePathCsv(*csv);
        ASSERT_GT(rows.size(), 10u) << *csv;

        std::ifstream problemIn(problemFile);
        const json problem = json::parse(problemIn);
        const json plan = json::parse(*readFile(s.plan));
        const double radius = plan.at("radius").get<double>();
        const json &steps = plan.at("steps");

        // The first row is the tip at the port, as the plan file says.
        EXPECT_EQ(rows.front().step, -1);
        EXPECT_EQ(rows.front().action, "start");
        EXPECT_LT((rows.front().pose.p - vectorOf(plan.at("port"))).norm(), 1e-12 * radius);
        EXPECT_LT((rows.front().pose.t - vectorOf(plan.at("insertion_direction")).normalized()).norm(), 1e-12);
        EXPECT_LT((rows.front().pose.b - vectorOf(plan.at("bevel_direction")).normalized()).norm(), 1e-12);

        // Every step in turn, each row named by its step's action; no two points farther apart
        // than R / 200 of arc (a chord is shorter than its arc); each target-reaching insertion
        // ends at its target.
        std::vector<Eigen::Vector3d> targets;
        for (const json &t : problem.at("targets"))
            targets.push_back(vectorOf(t));
        for (std::size_t i = 1; i < rows.size(); ++i)
        {
            const PathRow &row = rows[i];
            ASSERT_TRUE(row.step == rows[i - 1].step || row.step == rows[i - 1].step + 1)
                << "row " << i << ": step " << row.step << " after " << rows[i - 1].step;
            ASSERT_GE(row.step, 0);
            ASSERT_LT(std::size_t(row.step), steps.size());
            const json &step = steps[std::size_t(row.step)];
            EXPECT_EQ(row.action, step.at("action").get<std::string>()) << "row " << i;
            EXPECT_LE((row.pose.p - rows[i - 1].pose.p).norm(), radius / 200.0 * (1 + 1e-12)) << "row " << i;
            const bool lastOfStep = i + 1 == rows.size() || rows[i + 1].step != row.step;
            const int target = step.value("reaches_target", 0);
            if (lastOfStep && row.action == "insert" && target > 0)
                EXPECT_LT((row.pose.p - targets.at(std::size_t(target - 1))).norm(), 1e-9 * radius)
                    << "step " << row.step << " must end at target " << target;
        }
        EXPECT_EQ(std::size_t(rows.back().step) + 1, steps.size()) << "the path stops before the plan's last step";
        int spunBack = 0;  // retractions that go on after a spin: past the start of an earlier arc
        for (std::size_t i = 1; i + 1 < rows.size(); ++i)
            spunBack += rows[i].action == "spin" && rows[i + 1].action == "retract" ? 1 : 0;
        EXPECT_GE(spunBack, 1) << "the plan was expected to retract past a spin";

        // The independent replay of the poses, with the targets in the plan's order.
        std::vector<testing_support::Pose> poses;
        for (const PathRow &row : rows)
            poses.push_back(row.pose);
        std::vector<Eigen::Vector3d> inOrder;
        for (const json &t : plan.at("order"))
            inOrder.push_back(targets.at(std::size_t(t.get<int>() - 1)));
        ASSERT_EQ(inOrder.size(), targets.size());
        const Eigen::Vector3d lo = vectorOf(problem.at("tissue").at("min")),
                              hi = vectorOf(problem.at("tissue").at("max"));
        const testing_support::PathReport report = testing_support::replayPath(poses, radius, inOrder, lo, hi);
        EXPECT_TRUE(report.ok) << report.failures;
        EXPECT_EQ(report.targetsReached, targets.size());
        EXPECT_NEAR(report.inserted, plan.at("tissue_damage").get<double>(), 1e-9);
        EXPECT_NEAR(report.retracted, plan.at("retraction_length").get<double>(), 1e-9);
        EXPECT_EQ(report.spins, plan.at("turns").get<int>());
        std::cout << "[ INFO     ] " << problemFile.filename().string() << ": " << rows.size() << " tip points, "
                  << report.spins << " spins, inserted " << report.inserted << ", retracted " << report.retracted
                  << "\n";
    }

    TEST(CliPlan, SeveralPuncturesArePrintedWrittenAndReplayed)
    {
        // Two shallow targets too far apart for one constant-curvature puncture.
        const fs::path problem = writeProblem(R"({"needle": {"radius": 1.5},
            "targets": [[0.2, 0.5, 0.4], [0.8, 0.5, 0.4]], "ports": {"x": [0, 1], "y": [0, 1], "z": 0, "grid": [11, 11]},
            "search": {"rotation_samples": 91, "max_punctures": 2}})");
        const fs::path path = freshPath("path.csv");
        const SolvedFiles s = solve(problem, {"--path", path.string()});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        EXPECT_NE(s.run.out.find("2 punctures (no single puncture reaches every target):"), std::string::npos)
            << s.run.out;
        EXPECT_NE(s.run.out.find("  puncture 2: port ("), std::string::npos) << s.run.out;
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
        // --path: the first puncture's path, from its port.
        const json plan = json::parse(*readFile(s.plan));
        const std::vector<PathRow> rows = parsePathCsv(readFile(path).value_or(""));
        ASSERT_FALSE(rows.empty());
        EXPECT_LT((rows.front().pose.p - vectorOf(plan.at("insertions").at(0).at("port"))).norm(), 1e-12);
    }

    TEST(CliPlan, ALongStepNameKeepsASpaceBeforeItsValue)
    {
        // Bounded curvature, a 30-degree arc limit: an insertion of an arc and a straight piece,
        // whose name is longer than the summary's name column.
        const fs::path problem = writeProblem(R"({"needle": {"radius": 1.5, "steering": "bounded_curvature"},
            "targets": [[0.44339233167785286, 0.31322836085829175, 0.8964051025934597],
                        [0.40338696797005813, 0.5381012162199605, 1.7144446394025774],
                        [0.7701542001194368, 0.5274640350609942, 1.5679511829130965]],
            "ports": {"x": [0.5, 0.5], "y": [0, 0], "z": 0, "grid": [1, 1]}, "search": {"rotation_samples": 271},
            "tissue": {"min": [0, 0, 0], "max": [1, 1, 2]}, "limits": {"max_arc_angle_deg": 30}})");
        const SolvedFiles s = solve(problem, {});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        const std::size_t at = s.run.out.find("(arc, then straight)");
        ASSERT_NE(at, std::string::npos) << s.run.out;
        EXPECT_EQ(s.run.out.at(at + std::string("(arc, then straight)").size()), ' ') << s.run.out;
        const replay::Report report =
            replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
    }

    TEST(CliPlan, ALongValueKeepsASpaceBeforeThePublishedOne)
    {
        // Example 1 moved far from the origin, beside the paper's figures: its port's coordinates
        // fill the value column.
        const fs::path problem = writeProblem(R"({"needle": {"radius": 1.5},
            "targets": [[15000.3, -10499.35, 6001.5], [15000.4, -10499.7, 6001.4], [15000.1, -10499.5, 6001.6]],
            "ports": {"x": [15000.0, 15001.0], "y": [-10500.0, -10499.0], "z": 6000.0, "grid": [3, 3]},
            "search": {"rotation_samples": 31}, "reference": {"port": [0.55, 0.45]}})");
        const SolvedFiles s = solve(problem, {});
        ASSERT_EQ(s.run.exitCode, 0) << describe(s.run);
        const std::size_t row = s.run.out.find("optimal port");
        ASSERT_NE(row, std::string::npos) << s.run.out;
        const std::string line = s.run.out.substr(row, s.run.out.find('\n', row) - row);
        EXPECT_NE(line.find(") (0.5500, 0.4500)"), std::string::npos) << line;
    }

    TEST(CliPath, Example1TipPathReplaysIndependently)
    {
        // Example 1's tree of arcs retracts past a spin, spins back and retracts on: the path
        // covers every kind of motion.
        expectTipPathReplays(fs::path(NEEDLEPLAN_SOURCE_DIR) / "examples" / "paper_example1.json");
    }

    TEST(CliPath, NoPlanGivesOnlyTheHeader)
    {
        const fs::path problem = writeProblem(valid()
                                                  .set("needle", R"({"radius": 0.1})")
                                                  .set("targets", R"([[0.5, 0.5, 5.0]])")
                                                  .set("ports", R"({"x": [0, 1], "y": [0, 1], "z": 0, "grid": [3, 3]})")
                                                  .set("search", R"({"rotation_samples": 8})"));
        const fs::path path = freshPath("path.csv");
        const CliRun run = runCli({"plan", problem.string(), "--quiet", "--path", path.string()});
        EXPECT_EQ(run.exitCode, 2) << describe(run);
        EXPECT_EQ(readFile(path).value_or("(none)"), std::string(kPathHeader) + "\n");
    }

    // --slicer DIR: the Slicer files of a plan (SlicerSceneTest checks their content), and a
    // directory that cannot be made is one line and exit 1.
    TEST(CliSlicer, WritesTheFilesAndRefusesADirectoryItCannotMake)
    {
        const fs::path problem = freshPath("template.json");
        std::ofstream(problem) << R"({"needle": {"radius": 60, "steering": "bounded_curvature"},
            "targets": [[0.5, 12, -4.5], [-1.5, 24, -5.5]],
            "ports": {"origin": [-10, 0, 10], "u": [1, 0, 0], "v": [0, 0, -1], "spacing": [5, 5],
                      "grid": [5, 5], "direction": "normal"},
            "search": {"rotation_samples": 4},
            "obstacles": [{"type": "sphere", "name": "vessel", "center": [20, 10, 0], "radius": 2}]})";
        const fs::path dir = freshPath("slicer") / "made";
        const CliRun run = runCli({"plan", problem.string(), "--quiet", "--slicer", dir.string()});
        EXPECT_EQ(run.exitCode, 0) << describe(run);
        for (const char *file : {"path.mrk.json", "points.mrk.json", "channel.ply"})
            EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
        // A later run into the same directory leaves no file of an earlier plan there (another
        // puncture count's path), even when it finds no plan; the user's own files stay.
        std::ofstream(dir / "path_2.mrk.json") << "{}";
        std::ofstream(dir / "notes.txt") << "mine";
        const fs::path none = freshPath("template_none.json");
        std::ofstream(none) << readFile(problem).value().insert(1, R"("limits": {"max_insertion_length": 1},)");
        const CliRun noPlan = runCli({"plan", none.string(), "--quiet", "--slicer", dir.string()});
        EXPECT_EQ(noPlan.exitCode, 2) << describe(noPlan);
        for (const char *file : {"path.mrk.json", "path_2.mrk.json", "points.mrk.json", "channel.ply"})
            EXPECT_FALSE(fs::exists(dir / file)) << file;
        EXPECT_TRUE(fs::exists(dir / "notes.txt"));
        // A problem whose own mesh has a Slicer file's name in DIR: nothing is removed or written.
        const fs::path own = freshPath("own");
        fs::create_directories(own);
        fs::copy_file(fs::path(NEEDLEPLAN_SOURCE_DIR) / "tests" / "data" / "unit_cube.ply", own / "obstacle_1.ply");
        std::string text = readFile(problem).value();
        text.insert(text.find("\"obstacles\": [") + 14, R"({"type": "mesh", "file": "obstacle_1.ply", "scale": 0.1,
            "transform": [[1, 0, 0, 30], [0, 1, 0, 30], [0, 0, 1, 0], [0, 0, 0, 1]]}, )");
        std::ofstream(own / "p.json") << text;
        const CliRun clash = runCli({"plan", (own / "p.json").string(), "--quiet", "--slicer", own.string()});
        EXPECT_EQ(clash.exitCode, 1) << describe(clash);
        EXPECT_NE(clash.err.find("obstacle_1.ply: is the problem's own file, which the Slicer files would replace"),
                  std::string::npos)
            << clash.err;
        EXPECT_TRUE(fs::exists(own / "obstacle_1.ply"));
        EXPECT_FALSE(fs::exists(own / "path.mrk.json"));
        const CliRun bad = runCli({"plan", problem.string(), "--quiet", "--slicer", "/proc/no/such/dir"});
        EXPECT_EQ(bad.exitCode, 1) << describe(bad);
        EXPECT_EQ(bad.err, "needleplan: error: /proc/no/such/dir: cannot make the directory for the Slicer files\n");
    }

    // The shipped prostate example end to end: planned by the CLI from its files (organs as
    // glTF, cores from a Slicer markups file), every puncture replayed independently (the
    // replay reads the markups and the meshes itself), and each puncture's Slicer curve passing
    // through its cores.
    TEST(ProstateExample, PlansReplaysAndGoesBackToSlicer)
    {
        const fs::path problem = fs::path(NEEDLEPLAN_SOURCE_DIR) / "examples" / "prostate_biopsy" / "problem.json";
        const fs::path plan = freshPath("plan.json");
        const fs::path dir = freshPath("slicer");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string(), "--slicer", dir.string(), "--quiet"});
        ASSERT_EQ(run.exitCode, 0) << describe(run);
        const nlohmann::json doc = nlohmann::json::parse(readFile(plan).value());
        const replay::Report report = replay::replayPlan(doc, replay::worldFromProblemFile(problem.string()));
        EXPECT_TRUE(report.ok) << report.summary();
        ASSERT_GT(doc.at("punctures").get<int>(), 1);
        EXPECT_EQ(doc.at("target_labels").size(), 6u);
        const std::size_t punctures = doc.at("insertions").size();
        for (std::size_t k = 0; k < punctures; ++k)
        {
            const nlohmann::json curve =
                nlohmann::json::parse(readFile(dir / ("path_" + std::to_string(k + 1) + ".mrk.json")).value());
            const nlohmann::json &markup = curve.at("markups").at(0);
            EXPECT_EQ(markup.at("type"), "Curve");
            EXPECT_EQ(markup.at("coordinateSystem"), "RAS");
            const replay::World world = replay::worldFromProblemFile(problem.string());
            for (int target : doc.at("insertions").at(k).at("order").get<std::vector<int>>())
            {
                double nearest = 1e300;
                for (const nlohmann::json &c : markup.at("controlPoints"))
                    nearest = std::min(nearest, (Eigen::Vector3d(c.at("position").at(0), c.at("position").at(1),
                                                                 c.at("position").at(2)) -
                                                 world.targets.at(std::size_t(target - 1)))
                                                    .norm());
                EXPECT_LT(nearest, 1e-6) << "puncture " << k + 1 << ", target " << target;
            }
        }
        const nlohmann::json points = nlohmann::json::parse(readFile(dir / "points.mrk.json").value());
        EXPECT_EQ(points.at("markups").at(0).at("controlPoints").size(), punctures + 6);
        EXPECT_TRUE(fs::is_regular_file(dir / "channel.ply"));
    }

    // ---------------------------------------------------------------------------------------
    // Extreme but finite inputs: a plan, no plan, or an input error, never a NaN or infinity
    // ---------------------------------------------------------------------------------------

    struct ExtremeCase
    {
        std::string name;
        std::string problem;
        std::string fieldIfRejected;  // an input error must name this field

        friend void PrintTo(const ExtremeCase &c, std::ostream *os)
        {
            *os << c.name;
        }
    };

    class ExtremeInput : public ::testing::TestWithParam<ExtremeCase>
    {
    };

    TEST_P(ExtremeInput, CleanOutcome)
    {
        const ExtremeCase &c = GetParam();
        const fs::path problem = writeProblem(c.problem);
        const SolvedFiles s = solve(problem, {"--quiet"});
        const std::string context = "problem text:\n" + c.problem + "\n" + describe(s.run);

        EXPECT_FALSE(hasNonFinite(s.run.out)) << "stdout shows a NaN or infinity\n" << context;
        EXPECT_FALSE(hasNonFinite(s.run.err)) << context;
        switch (s.run.exitCode)
        {
            case 0:
            case 2:
            {
                EXPECT_TRUE(s.run.err.empty()) << context;
                const auto planText = readFile(s.plan);
                ASSERT_TRUE(planText) << context;
                const auto doc = parseJson(*planText);
                ASSERT_TRUE(doc) << *planText;
                expectAllFinite(*doc);
                const auto mapText = readFile(s.map);
                ASSERT_TRUE(mapText) << context;
                EXPECT_FALSE(hasNonFinite(*mapText)) << "map file:\n" << *mapText;
                if (s.run.exitCode == 0)
                {
                    const replay::Report report =
                        replay::replayPlanFile(s.plan.string(), replay::worldFromProblemFile(problem.string()));
                    EXPECT_TRUE(report.ok) << report.summary();
                }
                break;
            }
            case 1:
                expectOneLine(s.run.err, context);
                EXPECT_EQ(s.run.err.rfind("needleplan: error: " + problem.string() + ": ", 0), 0u) << context;
                EXPECT_NE(s.run.err.find("field '" + c.fieldIfRejected), std::string::npos)
                    << "an input error must name '" << c.fieldIfRejected << "'\n" << context;
                break;
            default:
                ADD_FAILURE() << "exit code must be 0, 1 or 2\n" << context;
        }
    }

    INSTANTIATE_TEST_SUITE_P(
        Cli, ExtremeInput,
        ::testing::Values(
            ExtremeCase{"HugeRadius",
                        valid().set("needle", R"({"radius": 1e200})").set("targets", R"([[0.3, 0.65, 1.5]])"),
                        "needle.radius"},
            ExtremeCase{"TinyProblemScale",
                        valid()
                            .set("needle", R"({"radius": 1e-300})")
                            .set("targets", R"([[0.0, 0.0, 1e-300]])")
                            .set("ports", R"({"x": [0, 0], "y": [0, 0], "z": 0, "grid": [1, 1]})"),
                        "needle.radius"},
            ExtremeCase{"CollinearTargets", with("targets", R"([[0.5, 0.5, 0.8], [0.5, 0.5, 1.2], [0.5, 0.5, 1.6]])"),
                        "targets"},
            ExtremeCase{"TargetsOnALineThroughAPort",
                        with("targets", R"([[0.25, 0.25, 0.5], [0.5, 0.5, 1.0], [0.75, 0.75, 1.5]])"), "targets"},
            ExtremeCase{"TargetOnTheTissueBoundary",
                        valid()
                            .set("targets", R"([[0.3, 0.65, 2.0]])")
                            .set("tissue", R"({"min": [0, 0, 0], "max": [1, 1, 2]})"),
                        "targets"},
            ExtremeCase{"TargetJustBelowTheSkin", with("targets", R"([[0.5, 0.5, 1e-9]])"), "targets"},
            ExtremeCase{"OnePort", with("ports", R"({"x": [0.5, 0.5], "y": [0.4, 0.4], "z": 0, "grid": [1, 1]})"),
                        "ports"},
            ExtremeCase{"NeedleAlmostAsThickAsItsRadius",
                        valid()
                            .set("needle", R"({"radius": 1.5, "diameter": 1.49})")
                            .set("obstacles", R"([{"type": "sphere", "center": [0.9, 0.9, 0.5], "radius": 0.05}])"),
                        "needle.diameter"},
            ExtremeCase{"ManySmallSpheres",
                        with("obstacles",
                             [] {
                                 std::string list = "[";
                                 for (int i = 0; i < 200; ++i)
                                     list += std::string(i ? ", " : "") + R"({"type": "sphere", "center": [)" +
                                             std::to_string(0.05 * (i % 20)) + ", " + std::to_string(0.1 * (i / 20)) +
                                             R"(, 0.3], "radius": 0.01})";
                                 return list + "]";
                             }()),
                        "obstacles"},
            ExtremeCase{"SmallestCollisionTolerance",
                        valid()
                            .set("search", R"({"rotation_samples": 12, "collision_tolerance": 1.5e-6})")
                            .set("obstacles", R"([{"type": "box", "min": [0.3, 0.3, 0.6], "max": [0.5, 0.5, 0.8]}])"),
                        "search.collision_tolerance"},
            ExtremeCase{"TheVesselMesh",
                        with("obstacles", std::string(R"([{"type": "mesh", "file": ")") + NEEDLEPLAN_SOURCE_DIR +
                                              R"(/examples/meshes/vessel.obj"}])"),
                        "obstacles"},
            ExtremeCase{"PortRangeWiderThanADouble",
                        with("ports", R"({"x": [-1e308, 1e308], "y": [0, 1], "z": 0, "grid": [5, 5]})"),
                        "ports.x"}),
        [](const ::testing::TestParamInfo<ExtremeCase> &info) { return info.param.name; });
    TEST(CliProgress, AnInfeasibleProblemWithLimitsSaysOneHundredPercentOnlyAtTheEnd)
    {
        // Naming the binding limit searches ports again; stderr (not a terminal here) shows those
        // ports too, and says 100 % once, on its last progress line, past the grid's 25 ports.
        const fs::path problem = writeProblem(with("limits", R"({"max_spins": 0, "max_arc_angle_deg": 170})"));
        const fs::path plan = freshPath("plan.json");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string(), "--threads", "2"});
        ASSERT_EQ(run.exitCode, 2) << describe(run);
        const auto planText = readFile(plan);
        ASSERT_TRUE(planText) << describe(run);
        const auto doc = parseJson(*planText);
        ASSERT_TRUE(doc && doc->is_object()) << *planText;
        EXPECT_EQ(doc->value("reason", std::string()), "the search finds plans, but none that meets limits.max_spins.")
            << *planText;

        std::vector<std::pair<unsigned long, unsigned long>> lines;  // (done, total) per progress line
        std::istringstream err(run.err);
        for (std::string line; std::getline(err, line);)
        {
            unsigned long done = 0, total = 0;
            int percent = 0;
            if (std::sscanf(line.c_str(), "needleplan: damage map %d%% (%lu/%lu ports)", &percent, &done, &total) == 3)
                lines.emplace_back(done, total);
        }
        ASSERT_FALSE(lines.empty()) << describe(run);
        EXPECT_LT(4 * lines.front().first, lines.front().second) << "the first ports done say the search runs\n"
                                                                  << describe(run);
        for (std::size_t i = 0; i + 1 < lines.size(); ++i)
            EXPECT_LT(lines[i].first, lines[i].second) << "line " << i << " says done too early\n" << describe(run);
        EXPECT_EQ(lines.back().first, lines.back().second) << describe(run);
        EXPECT_GT(lines.back().second, 25u) << "the explanation's ports are not in the progress\n" << describe(run);
    }

    /** FNV-1a, 64 bits: a compact fingerprint of a file for the bit-for-bit checks. */
    std::string fnv1a(const std::string &bytes)
    {
        std::uint64_t hash = 0xcbf29ce484222325ULL;
        for (unsigned char c : bytes)
            hash = (hash ^ c) * 0x100000001b3ULL;
        char text[17];
        std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
        return text;
    }

    TEST(ConstantCurvature, ReproducesThePaperModelsResultsBitForBit)
    {
        // tests/data/golden holds the plan files, and fingerprints of the damage maps, that the
        // command line wrote for these problems before bounded curvature existed (with each spin
        // back since written as the exact negation of the spin it undoes, not wrapped round to
        // within a bit of it). The paper's model (steering absent, or "constant_curvature") must
        // still write exactly those bytes.
        const std::string source = NEEDLEPLAN_SOURCE_DIR;
        std::map<std::string, std::string> maps;
        std::ifstream list(source + "/tests/data/golden/maps.fnv1a");
        for (std::string line; std::getline(list, line);)
            if (!line.empty() && line[0] != '#')
                maps[line.substr(0, line.find(' '))] = line.substr(line.find(' ') + 1);
        ASSERT_EQ(maps.size(), 4u);
        const std::vector<std::pair<std::string, std::string>> problems = {
            {"paper_example1", source + "/examples/paper_example1.json"},
            {"paper_example2", source + "/examples/paper_example2.json"},
            {"random_3t_spheres_s1", source + "/benchmarks/problems/random_3t_spheres_s1.json"},
            {"random_3t_mesh_s1", source + "/benchmarks/problems/random_3t_mesh_s1.json"}};
        for (const auto &[name, path] : problems)
        {
            const fs::path plan = freshPath("plan.json"), map = freshPath("map.csv");
            const CliRun run = runCli({"plan", path, "-o", plan.string(), "--map", map.string(), "--threads", "2"});
            ASSERT_EQ(run.exitCode, 0) << describe(run);
            EXPECT_EQ(readFile(plan).value_or(""),
                      readFile(source + "/tests/data/golden/" + name + ".plan.json").value_or("?"))
                << name;
            EXPECT_EQ(fnv1a(readFile(map).value_or("")), maps[name]) << name << ": the damage map changed";
        }
        // Saying "constant_curvature" is saying nothing.
        nlohmann::json example = nlohmann::json::parse(*readFile(source + "/examples/paper_example1.json"));
        example["needle"]["steering"] = "constant_curvature";
        example.erase("reference");
        const fs::path problem = writeProblem(example.dump());
        const fs::path plan = freshPath("plan.json");
        const CliRun run = runCli({"plan", problem.string(), "-o", plan.string()});
        ASSERT_EQ(run.exitCode, 0) << describe(run);
        EXPECT_EQ(readFile(plan).value_or(""),
                  readFile(source + "/tests/data/golden/paper_example1.plan.json").value_or("?"));
    }
}  // namespace
