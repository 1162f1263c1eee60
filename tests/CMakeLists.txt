find_package(GTest REQUIRED)
include(GoogleTest)

add_library(ssch_oracle STATIC oracle/exact_distance.cpp oracle/brute_force_distance.cpp oracle/exact_certificate.cpp
                               oracle/capsule.cpp oracle/exact_linear_program.cpp)
target_include_directories(ssch_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(NLopt REQUIRED)
target_link_libraries(ssch_oracle PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL NLopt::nlopt ssch_warnings)

# The real robots' bodies for the fitter's regression test and benchmark (the product's loader).
add_library(ssch_fit_test_support STATIC fit_support/robot_bodies.cpp)
target_include_directories(ssch_fit_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssch_fit_test_support PUBLIC ssch::fit PRIVATE ssch_warnings)

# The fitter benchmark's baselines (CGAL's minimum sphere and optimal box, exactly containing
# capsules), built always so that fit_baselines_test checks them in every build.
add_library(ssch_fit_baselines STATIC bench/fit_baselines.cpp)
target_include_directories(ssch_fit_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssch_fit_baselines PUBLIC ssch_oracle Eigen3::Eigen PRIVATE CGAL::CGAL
                                                                                 ssch_warnings)

# Test support shared by several tests: running the real tools as child processes, and the
# ground truth of motion safety (random motions, densely sampled braking motions).
add_library(ssch_test_support STATIC support/child_process.cpp support/braking_motion.cpp)
target_include_directories(ssch_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssch_test_support PUBLIC ssch::core PRIVATE ssch_warnings)

# One test executable per source file beside the concept it tests:
#   ssch_add_test(NAME [LABEL label] [library...])
# A label L is the ctest label of every test in NAME (ctest -L L), and the target ssch_tests_L
# builds all executables that carry it, so that a sanitizer build can build and run only those.
# The one label, "threads", marks the tests of the fitter's threads (parallel bodies and restarts,
# the stall guard's watchdog, the loader's child processes beside the caller's threads), which
# .ci/run runs again under ThreadSanitizer.
function(ssch_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL" "")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ssch::core ssch_oracle GTest::gtest_main ssch_warnings
                                        ${arg_UNPARSED_ARGUMENTS})
  target_compile_definitions(${name} PRIVATE SSCH_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  set(properties ENVIRONMENT "SSCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(arg_LABEL)
    list(APPEND properties LABELS ${arg_LABEL})
    if(NOT TARGET ssch_tests_${arg_LABEL})
      add_custom_target(ssch_tests_${arg_LABEL})
    endif()
    add_dependencies(ssch_tests_${arg_LABEL} ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

ssch_add_test(ssch_test)
ssch_add_test(gjk_test)
ssch_add_test(gjk_exact_test)
ssch_add_test(point_distance_test)
ssch_add_test(convex_hull_test)
ssch_add_test(volume_test)
ssch_add_test(support_mesh_test assimp::assimp)
ssch_add_test(model_json_test)
ssch_add_test(input_file_test)
ssch_add_test(json_text_test)
ssch_add_test(atomic_file_test ssch_test_support)
ssch_add_test(sample_robot_test assimp::assimp CGAL::CGAL)
ssch_add_test(intervals_test)
ssch_add_test(sweep_test)
ssch_add_test(lanes_test)
ssch_add_test(utf8_test)
ssch_add_test(number_text_test)
ssch_add_test(file_extension_test)
ssch_add_test(checker_containment_test)
ssch_add_test(checker_test ssch_test_support)
ssch_add_test(sweep_rounding_exact_test CGAL::CGAL mpfr)
# The same exact test against core's sweep, GJK and checker compiled without the rounding budget
# (their objects come first, so the archive's budgeted ones are not linked): it must find
# violations, which shows the exact oracles have teeth (rounding.hpp).
add_executable(sweep_rounding_unbudgeted_test sweep_rounding_exact_test.cpp
               ${PROJECT_SOURCE_DIR}/core/src/sweep.cpp ${PROJECT_SOURCE_DIR}/core/src/gjk.cpp
               ${PROJECT_SOURCE_DIR}/core/src/checker.cpp)
target_compile_definitions(sweep_rounding_unbudgeted_test PRIVATE SSCH_ROUNDING_BUDGET=0
                           SSCH_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
target_link_libraries(sweep_rounding_unbudgeted_test PRIVATE ssch::core ssch_oracle GTest::gtest_main
                                                             ssch_warnings CGAL::CGAL mpfr)
gtest_discover_tests(sweep_rounding_unbudgeted_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "Unbudgeted."
                     TEST_FILTER "*NearTouching*")
ssch_add_test(fit_optimizer_test LABEL threads ssch::fit CGAL::CGAL)
ssch_add_test(fit_validation_test ssch::fit)
ssch_add_test(fit_nlopt_test ssch::fit)
ssch_add_test(fit_capsule_test ssch::fit)
ssch_add_test(fit_refinement_test ssch::fit)
ssch_add_test(fit_cost_test ssch::fit)
ssch_add_test(fit_bodies_test LABEL threads ssch::fit)
ssch_add_test(heap_memory_test ssch::fit)
ssch_add_test(fit_restarts_test LABEL threads ssch::fit ssch_fit_test_support)
ssch_add_test(fit_regression_test ssch::fit ssch_fit_test_support)
ssch_add_test(canonical_frame_test ssch::fit ssch_fit_test_support)
ssch_add_test(fit_baselines_test ssch_fit_baselines)
ssch_add_test(child_process_test LABEL threads ssch::fit)
ssch_add_test(step_lp_test ssch::fit)
ssch_add_test(stall_guard_test LABEL threads ssch::fit NLopt::nlopt)
# lp_solve keeps its built-in BLAS: a fake libmyBLAS.so on the test's own library path, which the
# real dlopen finds, must not be loaded by lp_solve. The path is a DT_RPATH, not a DT_RUNPATH:
# under ASan the sanitizer's runtime calls dlopen, and glibc searches a DT_RUNPATH only for calls
# from the object that has it, but the executable's DT_RPATH for callers without one of their own.
add_library(fake_myblas MODULE support/fake_myblas.cpp)
set_target_properties(fake_myblas PROPERTIES OUTPUT_NAME myBLAS PREFIX lib SUFFIX .so
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_myblas)
target_link_libraries(fake_myblas PRIVATE ssch_warnings)
ssch_add_test(lpsolve_builtin_blas_test ssch_lpsolve ${CMAKE_DL_LIBS})
add_dependencies(lpsolve_builtin_blas_test fake_myblas)
set_target_properties(lpsolve_builtin_blas_test PROPERTIES
                      BUILD_RPATH ${CMAKE_CURRENT_BINARY_DIR}/fake_myblas)
target_link_options(lpsolve_builtin_blas_test PRIVATE "LINKER:--disable-new-dtags")
ssch_add_test(fit_loader_test LABEL threads ssch::fit assimp::assimp)
ssch_add_test(mesh_answer_test ssch::fit)
ssch_add_test(mesh_text_check_test ssch::fit)
ssch_add_test(fit_primitive_test ssch::fit CGAL::CGAL)
ssch_add_test(fit_input_rounding_test ssch::fit CGAL::CGAL)
ssch_add_test(fit_urdf_test ssch::fit)
ssch_add_test(yaml_text_test ssch::fit)
ssch_add_test(fit_robots_test ssch::fit urdfdom::urdfdom_model)
ssch_add_test(fit_cli_test ssch::fit ssch_test_support)
target_compile_definitions(fit_cli_test PRIVATE SSCH_FIT_EXE="$<TARGET_FILE:ssch-fit>")
add_dependencies(fit_cli_test ssch-fit)
ssch_add_test(fit_humanoid_test)
target_compile_definitions(fit_humanoid_test PRIVATE SSCH_FIT_EXE="$<TARGET_FILE:ssch-fit>")
add_dependencies(fit_humanoid_test ssch-fit)

# The hostile-input corpus: every case of bad_inputs/cases.txt through the real tools.
ssch_add_test(bad_inputs_test ssch_test_support)
target_compile_definitions(bad_inputs_test PRIVATE SSCH_FIT_EXE="$<TARGET_FILE:ssch-fit>"
                                                   SSCH_CHECK_EXE="$<TARGET_FILE:ssch-check>"
                                                   SSCH_INFO_EXE="$<TARGET_FILE:ssch-info>")
add_dependencies(bad_inputs_test ssch-fit ssch-check ssch-info)
# The cases are listed from the manifest when the test is built: rebuild when it changes.
set_source_files_properties(bad_inputs_test.cpp PROPERTIES OBJECT_DEPENDS
                            ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/cases.txt)

# Bit-identical outputs of ssch-fit (any --threads) and ssch-check (any run).
ssch_add_test(determinism_test LABEL threads ssch_test_support)
target_compile_definitions(determinism_test PRIVATE SSCH_FIT_EXE="$<TARGET_FILE:ssch-fit>"
                                                    SSCH_CHECK_EXE="$<TARGET_FILE:ssch-check>")
add_dependencies(determinism_test ssch-fit ssch-check)

# The ssch-check command line end to end: its summary against its own per-cycle CSV.
ssch_add_test(check_cli_test ssch_test_support)
target_compile_definitions(check_cli_test PRIVATE SSCH_CHECK_EXE="$<TARGET_FILE:ssch-check>")
add_dependencies(check_cli_test ssch-check)

add_subdirectory(fuzz)
add_subdirectory(soak)

if(SSCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

add_test(NAME cli_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors_test.sh $<TARGET_FILE:ssch-check>
                 $<TARGET_FILE:ssch-info> ${PROJECT_SOURCE_DIR})
