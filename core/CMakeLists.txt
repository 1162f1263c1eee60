add_library(ssch_core
  src/ssch.cpp
  src/gjk.cpp
  src/point_distance.cpp
  src/convex_hull.cpp
  src/volume.cpp
  src/support_mesh.cpp
  src/mesh_export.cpp
  src/atomic_file.cpp
  src/input_file.cpp
  src/json_text.cpp
  src/model.cpp
  src/model_json.cpp
  src/kinematics.cpp
  src/intervals.cpp
  src/sweep.cpp
  src/checker.cpp
  src/trajectory.cpp
  src/utf8.cpp
  src/number_text.cpp
)
add_library(ssch::core ALIAS ssch_core)
target_include_directories(ssch_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssch_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp CGAL::CGAL ssch_warnings)

add_executable(ssch-info cli/ssch_info.cpp)
target_link_libraries(ssch-info PRIVATE ssch::core CLI11::CLI11 ssch_warnings)

add_executable(ssch-check cli/ssch_check.cpp)
target_link_libraries(ssch-check PRIVATE ssch::core CLI11::CLI11 ssch_warnings)
target_compile_definitions(ssch-check PRIVATE SSCH_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
