# Ports: what feeds the core from outside. Each port is its own target.
add_subdirectory(sim)
