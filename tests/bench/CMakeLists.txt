# Google Benchmark programs (SSCH_BUILD_BENCH). Included from tests/CMakeLists.txt after ssch::core
# and ssch_oracle exist. Run them with scripts/bench-gjk (Release build, table of medians).
find_package(benchmark REQUIRED)
find_package(fcl REQUIRED)

add_executable(gjk_bench gjk_bench.cpp bench_main.cpp bench_support.cpp)
target_link_libraries(gjk_bench PRIVATE ssch::core ssch_oracle benchmark::benchmark fcl CGAL::CGAL
                                        ssch_warnings)
# The panda robot is looked up in ${SSCH_SOURCE_DIR}/../shared/robots/panda (or
# $SSCH_ROBOTS_DIR/panda at run time).
target_compile_definitions(gjk_bench PRIVATE SSCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Checker benchmark (scripts/bench-checker): ssch::Checker cycles on data/humanoid against FCL's
# discrete distance check of the same pairs. bench_support.cpp is reused for the CGAL hulls.
add_executable(checker_bench checker_bench.cpp checker_bench_support.cpp bench_main.cpp
                             bench_support.cpp)
target_include_directories(checker_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(checker_bench PRIVATE ssch::core benchmark::benchmark fcl CGAL::CGAL
                                            assimp::assimp ssch_warnings)
target_compile_definitions(checker_bench PRIVATE SSCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Fitter benchmark (scripts/bench-fit): every link of the real robots at n = 1..8 against the
# convex hull, CGAL's minimum sphere and optimal OBB, a PCA capsule and the optimal capsule.
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE ssch::fit ssch_fit_test_support ssch_fit_baselines
                                        CLI11::CLI11 ssch_warnings)
target_compile_definitions(fit_bench PRIVATE SSCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Second opinion on the prisms (docs/fit-benchmark.md, "Second opinion on the prisms"): a
# multistart COBYLA search independent of the fitter's, against fitBody on regular k-gon prisms
# (or, with --links, on links of the robots in ../shared/robots).
# The ctest runs only its sanity cases (cube at n = 8, tetrahedron at n = 4: vol/hull 1).
find_package(NLopt REQUIRED)
add_executable(fit_second_opinion fit_second_opinion.cpp)
target_include_directories(fit_second_opinion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fit_second_opinion PRIVATE ssch::fit ssch::core ssch_fit_test_support
                                                 NLopt::nlopt CLI11::CLI11 ssch_warnings)
target_compile_definitions(fit_second_opinion PRIVATE SSCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fit_second_opinion_sanity COMMAND fit_second_opinion --sanity-only --starts 8)

# The SLP's step LP: constraint generation against the whole LP (step_lp.hpp).
add_executable(step_lp_bench step_lp_bench.cpp bench_main.cpp)
target_include_directories(step_lp_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(step_lp_bench PRIVATE ssch::fit benchmark::benchmark ssch_warnings)
