# Benchmarks print JSON; they are built but never run as tests.
add_executable(bench_static bench_static.cpp)
target_link_libraries(bench_static PRIVATE bdem_core)
