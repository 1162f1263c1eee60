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
set(SSCH_FUZZ_NAMES model_json trajectory gjk)

# The targets reach only the core sources without CGAL and assimp: in the clang build, only those
# are compiled (the exact volume and the mesh export would double the build time).
if(SSCH_FUZZ)
  get_target_property(core_sources ssch_core SOURCES)
  list(FILTER core_sources EXCLUDE REGEX "(volume|support_mesh|mesh_export)\\.cpp$")
  list(TRANSFORM core_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
  add_library(ssch_fuzz_core STATIC ${core_sources})
  target_include_directories(ssch_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(ssch_fuzz_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                       PRIVATE ssch_warnings)
  set(core ssch_fuzz_core)
else()
  set(core ssch::core)
endif()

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
  target_link_libraries(${target} PRIVATE ${core} ssch_warnings)
  target_compile_definitions(${target}
                             PRIVATE SSCH_HUMANOID_MODEL="${PROJECT_SOURCE_DIR}/data/humanoid/model.json")
  # One line per target for scripts/fuzz: NAME, the binary, the seeds.
  string(REPLACE ";" " " seed_list "${seeds}")
  string(APPEND SSCH_FUZZ_MANIFEST "${name} $<TARGET_FILE:${target}> ${seed_list}\n")
endforeach()
if(SSCH_FUZZ)
  add_custom_target(fuzz_targets DEPENDS fuzz_model_json fuzz_trajectory fuzz_gjk)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz_targets.txt CONTENT "${SSCH_FUZZ_MANIFEST}")
endif()
