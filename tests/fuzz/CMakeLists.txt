# Fuzz targets (issue 5): one entry point per file, LLVMFuzzerTestOneInput, built two ways:
#  - SSCH_FUZZ=ON (clang, own build dir): fuzz_NAME, a libFuzzer binary with ASan and UBSan;
#    .ci/run runs each for a fixed time on the seeds below (scripts/fuzz);
#  - otherwise (with the tests): replay_NAME, which feeds the seeds and the regression corpus
#    (regressions/NAME/, every crash the fuzzer found) through the same entry point in ctest.
# Seeds per target: the sample data and the hostile-input corpus of the same kind.
set(SSCH_FUZZ_SEEDS_model_json ${PROJECT_SOURCE_DIR}/data/humanoid/model.json
                               ${PROJECT_SOURCE_DIR}/tests/bad_inputs/model)
set(SSCH_FUZZ_SEEDS_trajectory ${PROJECT_SOURCE_DIR}/data/humanoid/hands-approach.csv
                               ${PROJECT_SOURCE_DIR}/tests/bad_inputs/csv)
set(SSCH_FUZZ_SEEDS_gjk ${CMAKE_CURRENT_SOURCE_DIR}/seeds/gjk)
set(SSCH_FUZZ_SEEDS_urdf ${PROJECT_SOURCE_DIR}/data/humanoid/humanoid.urdf
                         ${PROJECT_SOURCE_DIR}/tests/bad_inputs/urdf ${CMAKE_CURRENT_SOURCE_DIR}/seeds/urdf)
# Answers as encodeMeshAnswer writes them (little-endian, x86-64): a tetrahedron; two named parts
# with ignored points and lines; no parts.
set(SSCH_FUZZ_SEEDS_mesh_answer ${CMAKE_CURRENT_SOURCE_DIR}/seeds/mesh_answer)
# Fit configs: the YAML corpus cases, and the humanoid's JSON config (JSON is YAML).
set(SSCH_FUZZ_SEEDS_fit_config ${PROJECT_SOURCE_DIR}/data/humanoid/fit-config.json
                               ${PROJECT_SOURCE_DIR}/tests/bad_inputs/config)
# Text meshes for the reader's own pass (checkMeshText): the hostile meshes and the humanoid's.
set(SSCH_FUZZ_SEEDS_mesh_text ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh
                              ${PROJECT_SOURCE_DIR}/data/humanoid/meshes)
set(SSCH_FUZZ_NAMES model_json trajectory gjk urdf mesh_answer fit_config mesh_text)

# The fixed meshes that every mesh element of a fuzzed URDF is redirected to (fuzz_urdf.cpp).
# Any filename goes to a usable one: a box, two assimp nodes, the segment and polygon fallbacks
# (all small: the humanoid's 26 bodies then take milliseconds, not a second, under ASan). The
# unusable ones are picked only by their own file name (so that the humanoid seed, with 20 meshes,
# gets through): no triangles, not a mesh, a single vertex.
set(SSCH_FUZZ_URDF_MESHES
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/urdf/meshes/box.stl
    ${CMAKE_CURRENT_SOURCE_DIR}/urdf_meshes/two-parts.obj
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh/collinear.obj
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh/coplanar.obj)
set(SSCH_FUZZ_URDF_NAMED_MESHES
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh/lines-and-points-only.obj
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh/garbage.stl
    ${PROJECT_SOURCE_DIR}/tests/bad_inputs/mesh/single-vertex.obj)
list(TRANSFORM SSCH_FUZZ_URDF_MESHES PREPEND "any " OUTPUT_VARIABLE any_lines)
list(TRANSFORM SSCH_FUZZ_URDF_NAMED_MESHES PREPEND "named " OUTPUT_VARIABLE named_lines)
list(JOIN any_lines "\n" any_lines)
list(JOIN named_lines "\n" named_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/urdf_meshes.txt "${any_lines}\n${named_lines}\n")

# The URDF target needs the fitter (CGAL, assimp, urdfdom), so the clang build compiles the core
# and the fitter whole, and every target links the same core.
foreach(name IN LISTS SSCH_FUZZ_NAMES)
  set(seeds ${SSCH_FUZZ_SEEDS_${name}})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND seeds ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(SSCH_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target replay_${name})
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${name} COMMAND ${target} ${seeds})
  endif()
  target_link_libraries(${target} PRIVATE ssch::core ssch_warnings)
  target_compile_definitions(${target}
                             PRIVATE SSCH_HUMANOID_MODEL="${PROJECT_SOURCE_DIR}/data/humanoid/model.json")
  if(name MATCHES "^(urdf|mesh_answer|fit_config|mesh_text)$")
    target_link_libraries(${target} PRIVATE ssch::fit)
  endif()
  if(name STREQUAL "urdf")
    target_compile_definitions(${target} PRIVATE
                               SSCH_FUZZ_URDF_MESHES="${CMAKE_CURRENT_BINARY_DIR}/urdf_meshes.txt"
                               SSCH_HUMANOID_DIR="${PROJECT_SOURCE_DIR}/data/humanoid")
  endif()
  # One line per target for scripts/fuzz: NAME, the binary, the seeds.
  string(REPLACE ";" " " seed_list "${seeds}")
  string(APPEND SSCH_FUZZ_MANIFEST "${name} $<TARGET_FILE:${target}> ${seed_list}\n")
endforeach()
if(SSCH_FUZZ)
  list(TRANSFORM SSCH_FUZZ_NAMES PREPEND fuzz_ OUTPUT_VARIABLE fuzz_binaries)
  add_custom_target(fuzz_targets DEPENDS ${fuzz_binaries})
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz_targets.txt CONTENT "${SSCH_FUZZ_MANIFEST}")
endif()
