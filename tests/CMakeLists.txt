find_package(GTest REQUIRED)
find_package(Boost 1.74 REQUIRED)
include(GoogleTest)

# The independent replay every accepted plan goes through: its own kinematics (Eigen
# AngleAxis rotations), its own reading of the plan and problem JSON; it shares no code
# with the library.
add_library(needleplan_replay STATIC support/Replay.cpp)
target_include_directories(needleplan_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needleplan_replay PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE assimp::assimp)

# The HRA atlas meshes of the real-data smoke test (read-only, outside the repository; the
# test skips when they are absent).
set(NEEDLEPLAN_ATLAS_DIR "${PROJECT_SOURCE_DIR}/../shared/data/anatomy/hra-male-pelvis" CACHE PATH
  "Directory of the HRA male pelvis glTF files (VH_M_Prostate.glb, VH_M_Urethra.glb)")
set(NEEDLEPLAN_TEST_DEFINITIONS
  NEEDLEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NEEDLEPLAN_ATLAS_DIR="${NEEDLEPLAN_ATLAS_DIR}"
  NEEDLEPLAN_CLI="$<TARGET_FILE:needleplan_cli>")
if(NEEDLEPLAN_SANITIZE)
  list(APPEND NEEDLEPLAN_TEST_DEFINITIONS NEEDLEPLAN_SANITIZED=1)  # instrumented: slower
endif()

function(needleplan_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE needleplan_solver needleplan_replay GTest::gtest_main Boost::boost
    nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE ${NEEDLEPLAN_TEST_DEFINITIONS})
  add_dependencies(${name} needleplan_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

needleplan_test(test_geometry geometry/ArcTest.cpp geometry/FirstArcFamilyTest.cpp geometry/TurningPointTest.cpp
  geometry/ReachabilityToriTest.cpp
  geometry/SteeringTest.cpp geometry/CsPathTest.cpp geometry/LateralReachTest.cpp
  geometry/LengthBudgetTest.cpp geometry/TriangleMeshTest.cpp)
needleplan_test(test_search search/PaperExamplesTest.cpp search/SearchTest.cpp search/ObstaclesTest.cpp
  search/TreeOfArcsTest.cpp search/ClinicalLimitsTest.cpp search/OrderSearchTest.cpp
  search/IntermediateTurnsTest.cpp search/BranchAndBoundTest.cpp search/BoundedCurvatureTest.cpp
  search/RefinementTest.cpp search/PuncturesTest.cpp search/CurvatureBoundsTest.cpp search/ChainCostBoundTest.cpp
  search/FastEnumerationTest.cpp search/ContinuousBoundTest.cpp
  search/ExhaustiveSearchTest.cpp search/TurnCacheTest.cpp)
# ArcTest checks the geometry's internal per-arc distance; BranchAndBoundTest reaches into the
# search's internals.
target_include_directories(test_geometry PRIVATE ${PROJECT_SOURCE_DIR}/src/geometry)
target_include_directories(test_search PRIVATE ${PROJECT_SOURCE_DIR}/src/search)
needleplan_test(test_plan plan/ProblemReaderTest.cpp plan/PlanTest.cpp plan/ReplayCurvatureTest.cpp
  plan/TemplatePortsTest.cpp plan/SlicerMarkupsTest.cpp plan/SlicerSceneTest.cpp)
needleplan_test(test_cli cli/CliTest.cpp)
needleplan_test(test_validity validity/FclArcValidatorTest.cpp validity/PathClearanceTest.cpp validity/MeshObstacleTest.cpp)
needleplan_test(test_property property/RandomProblemsTest.cpp)

# The pictures: the CLI's files rendered by the plotting script with Debian's matplotlib.
add_test(NAME plots_example1
  COMMAND ${CMAKE_COMMAND} -E env PYTHONNOUSERSITE=1
    /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/plots/check_plots.sh $<TARGET_FILE:needleplan_cli> ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/plots)

function(needleplan_ompl_test name)
  needleplan_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE needleplan_planners)
endfunction()

needleplan_ompl_test(test_statespaces statespaces/NeedleStateSpaceTest.cpp statespaces/ControlTest.cpp)
needleplan_ompl_test(test_planners planners/MultiTargetInsertionPlannerTest.cpp planners/OmplPipelineTest.cpp validity/OmplValidityTest.cpp
  planners/SequentialTargetsPlannerTest.cpp planners/ProblemSetupTest.cpp planners/PlannerContractTest.cpp planners/BoundedCurvaturePipelineTest.cpp)
needleplan_ompl_test(test_reliability reliability/LibraryApiBadInputTest.cpp)

# The consumer project, built against the installed package, and a check of the plan it wrote.
set(NEEDLEPLAN_CONSUMER_FLAGS "")
if(NEEDLEPLAN_SANITIZE)
  set(NEEDLEPLAN_CONSUMER_FLAGS "-fsanitize=${NEEDLEPLAN_SANITIZE}")  # the installed libraries need it
endif()
add_test(NAME ompl_consumer_builds_and_runs
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/consumer "${NEEDLEPLAN_CONSUMER_FLAGS}")
set_tests_properties(ompl_consumer_builds_and_runs PROPERTIES FIXTURES_SETUP consumer_plan TIMEOUT 600)
add_executable(test_consumer consumer/ConsumerPlanTest.cpp)
target_link_libraries(test_consumer PRIVATE needleplan_solver needleplan_replay GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_consumer PRIVATE ${NEEDLEPLAN_TEST_DEFINITIONS}
  NEEDLEPLAN_CONSUMER_PLAN="${CMAKE_CURRENT_BINARY_DIR}/consumer/plan.json"
  NEEDLEPLAN_CONSUMER_PATH="${CMAKE_CURRENT_BINARY_DIR}/consumer/path.csv")
add_test(NAME ompl_consumer_plan_replays COMMAND test_consumer)
set_tests_properties(ompl_consumer_plan_replays PROPERTIES FIXTURES_REQUIRED consumer_plan)

# The benchmark programs' command lines: bad ones refused in one line, never an abort.
if(TARGET map_benchmark)
  add_test(NAME benchmark_programs_refuse_bad_arguments
    COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/benchmark/check_arguments.sh
      ${PROJECT_BINARY_DIR}/benchmarks ${PROJECT_SOURCE_DIR})
endif()

# The benchmark pipeline's smoke run: config -> OMPL logs -> Planner Arena database -> plots and
# summary (scripts/benchmark.sh), then a test that checks the files and replays every answer.
# OMPL's Benchmark keeps a few allocations to exit, so leak checks are off for the run alone.
if(TARGET planner_arena_benchmark)
  add_test(NAME benchmark_smoke_run
    COMMAND ${CMAKE_COMMAND} -E env PYTHONNOUSERSITE=1 ASAN_OPTIONS=detect_leaks=0
      NEEDLEPLAN_RUNNER=$<TARGET_FILE:planner_arena_benchmark>
      /bin/bash ${PROJECT_SOURCE_DIR}/scripts/benchmark.sh ${CMAKE_CURRENT_SOURCE_DIR}/benchmark/smoke.json
      ${CMAKE_CURRENT_BINARY_DIR}/benchmark_smoke)
  set_tests_properties(benchmark_smoke_run PROPERTIES FIXTURES_SETUP benchmark_smoke TIMEOUT 300)
  add_executable(test_benchmark benchmark/BenchmarkSmokeTest.cpp)
  target_link_libraries(test_benchmark PRIVATE needleplan_replay GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_benchmark PRIVATE ${NEEDLEPLAN_TEST_DEFINITIONS})
  add_dependencies(test_benchmark planner_arena_benchmark)
  gtest_discover_tests(test_benchmark DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED benchmark_smoke
    ENVIRONMENT NEEDLEPLAN_SMOKE_OUT=${CMAKE_CURRENT_BINARY_DIR}/benchmark_smoke)
endif()
