# The soak test (scripts/soak; not in ctest: it runs for many minutes).
add_executable(ssch_soak soak.cpp)
target_link_libraries(ssch_soak PRIVATE ssch_test_support CLI11::CLI11 ssch_warnings)
