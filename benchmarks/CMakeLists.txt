add_executable(map_benchmark map_benchmark.cpp)
target_link_libraries(map_benchmark PRIVATE needleplan_fcl)
target_compile_options(map_benchmark PRIVATE ${NEEDLEPLAN_WARNINGS})
target_compile_definitions(map_benchmark PRIVATE
  NEEDLEPLAN_EXAMPLE1="${PROJECT_SOURCE_DIR}/examples/paper_example1.json")

add_executable(ompl_planner_benchmark ompl_planner_benchmark.cpp)
target_link_libraries(ompl_planner_benchmark PRIVATE needleplan_ompl)
target_compile_options(ompl_planner_benchmark PRIVATE ${NEEDLEPLAN_WARNINGS})
target_compile_definitions(ompl_planner_benchmark PRIVATE
  NEEDLEPLAN_EXAMPLE1="${PROJECT_SOURCE_DIR}/examples/paper_example1.json")

add_executable(convergence_study convergence_study.cpp)
target_link_libraries(convergence_study PRIVATE needleplan_fcl)
target_compile_options(convergence_study PRIVATE ${NEEDLEPLAN_WARNINGS})
target_compile_definitions(convergence_study PRIVATE
  NEEDLEPLAN_EXAMPLE1="${PROJECT_SOURCE_DIR}/examples/paper_example1.json")

add_executable(order_search_benchmark order_search_benchmark.cpp)
target_link_libraries(order_search_benchmark PRIVATE needleplan_fcl Boost::program_options)
target_compile_options(order_search_benchmark PRIVATE ${NEEDLEPLAN_WARNINGS})

add_executable(make_problem_suite make_problem_suite.cpp)
target_link_libraries(make_problem_suite PRIVATE needleplan_core)
target_compile_options(make_problem_suite PRIVATE ${NEEDLEPLAN_WARNINGS})
target_compile_definitions(make_problem_suite PRIVATE NEEDLEPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(planner_arena_benchmark planner_arena_benchmark.cpp)
target_link_libraries(planner_arena_benchmark PRIVATE needleplan_ompl nlohmann_json::nlohmann_json)
target_compile_options(planner_arena_benchmark PRIVATE ${NEEDLEPLAN_WARNINGS})
