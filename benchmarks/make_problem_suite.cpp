// Writes the benchmark problem suite, reproducibly: seeded random families of 3, 5 and 8
// targets in Example 1's tissue box (plan/RandomProblem.h), each without obstacles, with a few
// spheres, and with the vessel mesh of examples/meshes/vessel.obj, three seeds each.
// The paper's two examples are used from examples/ as they are.
// Bounded curvature (needle.steering "bounded_curvature", docs/format.md): the same problems
// as the first seed of every family, as random_NT_KIND_bounded_s1.json, and Example 1 as
// paper_example1_bounded.json (a copy of examples/paper_example1.json without its reference
// block, which is the paper's constant-curvature plan), so that each bounded problem has its
// constant-curvature twin in the suite.
//
// Usage: make_problem_suite OUT_DIR (the committed suite is benchmarks/problems)
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/ProblemReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"
#include "support/ProgramArguments.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace needleplan;
namespace fs = std::filesystem;

static int run(int argc, char **argv)
{
    const benchmark_support::PositionalArguments arguments("make_problem_suite", argc, argv, {"OUT_DIR"}, 1);
    const fs::path out = fs::absolute(arguments.text(0, ""));
    fs::create_directories(out);
    const fs::path vessel = fs::path(NEEDLEPLAN_SOURCE_DIR) / "examples" / "meshes" / "vessel.obj";
    int written = 0;
    for (std::size_t targets : {3, 5, 8})
        for (const std::string kind : {"free", "spheres", "mesh"})
            for (std::uint64_t seed = 1; seed <= 3; ++seed)
            {
                RandomProblemSpec spec;
                spec.targets = targets;
                spec.spheres = kind == "spheres" ? 4 : 0;
                spec.seed = 10000 * targets + seed;
                spec.ports.nx = spec.ports.ny = 11;
                spec.rotationSamples = 91;
                Problem problem = randomProblem(spec);
                if (kind == "mesh")
                {
                    MeshObstacle mesh;
                    mesh.file = vessel.lexically_normal().string();
                    mesh.mesh = readMeshFile(vessel.string());
                    problem.meshes.push_back(std::move(mesh));
                }
                const std::string family = "random_" + std::to_string(targets) + "t_" + kind;
                std::ofstream(out / (family + "_s" + std::to_string(seed) + ".json"))
                    << problemToJson(problem, out.string());
                ++written;
                if (seed == 1)
                {
                    problem.steering = Steering::BoundedCurvature;
                    std::ofstream(out / (family + "_bounded_s1.json")) << problemToJson(problem, out.string());
                    ++written;
                }
            }
    Problem example1 = readProblemFile(NEEDLEPLAN_EXAMPLE1);
    example1.steering = Steering::BoundedCurvature;
    std::ofstream(out / "paper_example1_bounded.json") << problemToJson(example1, out.string());
    ++written;
    std::printf("wrote %d problems to %s\n", written, out.string().c_str());
    return 0;
}

int main(int argc, char **argv)
{
    return benchmark_support::guardedMain("make_problem_suite", argc, argv, run);
}
