# Examples, tools and benchmarks (top level only).
add_subdirectory(tool)
add_subdirectory(bench)
