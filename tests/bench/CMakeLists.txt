# Google Benchmark programs (SSCH_BUILD_BENCH). Included from tests/CMakeLists.txt after ssch::core
# and ssch_oracle exist. Run them with scripts/bench-gjk (Release build, table of medians).
find_package(benchmark REQUIRED)
find_package(fcl REQUIRED)

add_executable(gjk_bench gjk_bench.cpp bench_support.cpp)
target_link_libraries(gjk_bench PRIVATE ssch::core ssch_oracle benchmark::benchmark fcl CGAL::CGAL
                                        ssch_warnings)
# The panda robot is looked up in ${SSCH_SOURCE_DIR}/../shared/robots/panda (or
# $SSCH_ROBOTS_DIR/panda at run time).
target_compile_definitions(gjk_bench PRIVATE SSCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
