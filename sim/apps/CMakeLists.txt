# The rope_* binaries that need the simulation. Each lands in <build>/bin.

# --- worlds ------------------------------------------------------------------------------------
rope_add_executable(rope_world SOURCES rope_world.cc DEPS rope::sim_worldgen CLI11::CLI11)

# --- perception --------------------------------------------------------------------------------

# --- planning ----------------------------------------------------------------------------------
