# ssch-fit: fits sphere swept convex hulls to meshes (paper Sec. V-B). DESIGN.md, "ssch-fit".

# lp_solve 5.5: Debian ships only static archives (liblpsolve55-dev), without a CMake or
# pkg-config file, so it is found by hand. The archive needs colamd, libm and libdl.
find_path(LPSOLVE_INCLUDE_DIR lpsolve/lp_lib.h REQUIRED)
find_library(LPSOLVE_LIBRARY NAMES lpsolve55_pic lpsolve55 REQUIRED)
find_library(COLAMD_LIBRARY NAMES colamd REQUIRED)
find_package(Threads REQUIRED)
# urdfdom (found at the top level): its model target brings console_bridge and TinyXML, which
# urdf_loader.cpp uses too (urdfdom's log, the file order of links and joints).
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)  # Debian's 0.7 names its target yaml-cpp, without a namespace
# Every make_lp() of Debian's build tries to dlopen an optional external BLAS; the wrap refuses
# that one name at once (src/lpsolve_builtin_blas.cpp says why). The wrapper's archive comes after
# lp_solve's on the link line, so the linker finds __wrap_dlopen once lp_lib.o asks for it.
add_library(ssch_lpsolve_builtin_blas STATIC src/lpsolve_builtin_blas.cpp)
target_link_libraries(ssch_lpsolve_builtin_blas PRIVATE ssch_warnings)
add_library(ssch_lpsolve INTERFACE)
target_include_directories(ssch_lpsolve SYSTEM INTERFACE ${LPSOLVE_INCLUDE_DIR})
target_link_libraries(ssch_lpsolve INTERFACE ${LPSOLVE_LIBRARY} ssch_lpsolve_builtin_blas
                                             ${COLAMD_LIBRARY} m ${CMAKE_DL_LIBS})
target_link_options(ssch_lpsolve INTERFACE "LINKER:--wrap=dlopen")

add_library(ssch_fit
  src/child_process.cpp
  src/mesh_loader.cpp
  src/mesh_answer.cpp
  src/hull_points.cpp
  src/radius.cpp
  src/fit_objective.cpp
  src/initial_guess.cpp
  src/line_search.cpp
  src/step_lp.cpp
  src/slp_optimizer.cpp
  src/refinement.cpp
  src/stall_guard.cpp
  src/nlopt_optimizer.cpp
  src/validation.cpp
  src/canonical_frame.cpp
  src/fit_cost.cpp
  src/fit_bodies.cpp
  src/heap_memory.cpp
  src/fitter.cpp
  src/mesh_split.cpp
  src/mesh_text_check.cpp
  src/primitive_mesh.cpp
  src/urdf_loader.cpp
  src/fit_config.cpp
  src/yaml_text.cpp
  src/ignore_pairs.cpp
  src/urdf_model.cpp
)
add_library(ssch::fit ALIAS ssch_fit)
target_include_directories(ssch_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssch_fit
  PUBLIC ssch::core Threads::Threads
  PRIVATE assimp::assimp CGAL::CGAL ssch_lpsolve urdfdom::urdfdom_model NLopt::nlopt yaml-cpp ssch_warnings)

add_executable(ssch-fit cli/ssch_fit.cpp)
target_include_directories(ssch-fit PRIVATE ${PROJECT_SOURCE_DIR}/core/cli)
target_link_libraries(ssch-fit PRIVATE ssch::fit CLI11::CLI11 ssch_warnings)
