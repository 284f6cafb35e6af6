# needleplan_validity: collision checks with FCL (boxes, meshes, capsule chains) and a problem's
# arc checks composed (makeArcValidator). Depends on the core and FCL.
add_library(needleplan_validity
  src/ObstacleEnvironment.cpp
  src/MeshInside.cpp
  src/FclArcValidator.cpp
  src/ProblemArcValidator.cpp
  src/PathClearance.cpp
)
needleplan_library(needleplan_validity validity)
target_link_libraries(needleplan_validity PUBLIC needleplan_core PRIVATE fcl)
