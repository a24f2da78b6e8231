# Examples, tools and benchmarks (top level only).
