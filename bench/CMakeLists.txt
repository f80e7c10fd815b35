# Benchmarks print JSON; they are built but never run as tests.
add_executable(bench_static bench_static.cpp)
target_link_libraries(bench_static PRIVATE bdem_core)
add_executable(bench_explicit bench_explicit.cpp)
target_link_libraries(bench_explicit PRIVATE bdem_core)
add_executable(bench_packing bench_packing.cpp)
target_link_libraries(bench_packing PRIVATE bdem_core)
add_executable(bench_cutting bench_cutting.cpp)
target_link_libraries(bench_cutting PRIVATE bdem_core)
