# Benchmarks (never part of the test run): make bench.
add_executable(msdm_bench_engine bench_engine.cpp)
target_link_libraries(msdm_bench_engine PRIVATE msdm_core benchmark::benchmark msdm_build_flags)
target_include_directories(msdm_bench_engine PRIVATE ${PROJECT_SOURCE_DIR}/msdm/tests)
