// Writes the benchmark problem suite, reproducibly: seeded random families of 3, 5 and 8
// targets in Example 1's tissue box (plan/RandomProblem.h), each without obstacles, with a few
// spheres, and with the vessel mesh of examples/meshes/vessel.obj, three seeds each.
// The paper's two examples are used from examples/ as they are.
//
// Usage: make_problem_suite OUT_DIR (the committed suite is benchmarks/problems)
#include "needleplan/plan/MeshReader.h"
#include "needleplan/plan/ProblemWriter.h"
#include "needleplan/plan/RandomProblem.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace needleplan;
namespace fs = std::filesystem;

int main(int argc, char **argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: make_problem_suite OUT_DIR\n");
        return 1;
    }
    const fs::path out = fs::absolute(argv[1]);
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
                    problem.meshes.push_back({vessel.lexically_normal().string(), readMeshFile(vessel.string())});
                const fs::path file = out / ("random_" + std::to_string(targets) + "t_" + kind + "_s" +
                                             std::to_string(seed) + ".json");
                std::ofstream(file) << problemToJson(problem, out.string());
                ++written;
            }
    std::printf("wrote %d problems to %s\n", written, out.string().c_str());
    return 0;
}
