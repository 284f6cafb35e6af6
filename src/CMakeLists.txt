# needleplan_core: the pure geometry, the plan model and the search (Eigen only; no OMPL, no FCL).
add_library(needleplan_core
  geometry/Angles.cpp
  geometry/Arc.cpp
  geometry/ArcDistance.cpp
  geometry/LateralReach.cpp
  geometry/LengthBudget.cpp
  geometry/CsPath.cpp
  geometry/BoundedTurningPoints.cpp
  geometry/TipFrame.cpp
  geometry/TipMotion.cpp
  geometry/PointSteering.cpp
  geometry/TriangleMesh.cpp
  geometry/FirstArcFamily.cpp
  geometry/TurningPoint.cpp
  geometry/ReachabilityTori.cpp
  plan/Plan.cpp
  plan/PlanWriter.cpp
  plan/ProblemReader.cpp
  plan/ProblemValidation.cpp
  plan/CoordinateSystem.cpp
  plan/MeshReader.cpp
  plan/MeshWriter.cpp
  plan/PathResampling.cpp
  plan/SlicerMarkups.cpp
  plan/StrictJson.cpp
  plan/TubeMesh.cpp
  plan/ObstacleAt.cpp
  plan/RandomProblem.cpp
  plan/ProblemWriter.cpp
  plan/PlanSampling.cpp
  plan/SolverFrame.cpp
  plan/SlicerScene.cpp
  search/AnalyticArcValidator.cpp
  search/DamageMaps.cpp
  search/IndependentInsertions.cpp
  search/IntermediateWaypoints.cpp
  search/CandidateTree.cpp
  search/ChainCostBound.cpp
  search/FixedOrderEnumeration.cpp
  search/TurnCache.cpp
  search/MultiTargetSearch.cpp
  search/OrderSearch.cpp
  search/ChainStates.cpp
  search/PortSweep.cpp
  search/ContinuousBound.cpp
  search/Refinement.cpp
  search/NextTargetBound.cpp
  search/RemainingDamageBound.cpp
  search/SearchSettingsFor.cpp
)
target_include_directories(needleplan_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_options(needleplan_core PRIVATE ${NEEDLEPLAN_WARNINGS})
set_target_properties(needleplan_core PROPERTIES OUTPUT_NAME needleplan_core EXPORT_NAME core
  POSITION_INDEPENDENT_CODE ON)
add_library(needleplan::core ALIAS needleplan_core)
target_link_libraries(needleplan_core PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json assimp::assimp Boost::boost NLopt::nlopt)
