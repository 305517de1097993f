# Tests of rope::sim core.
rope_add_test(sim_cli_test SOURCES cli_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_atomic_file_test SOURCES atomic_file_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_isolated_call_test SOURCES isolated_call_test.cc DEPS rope::sim rope_sim_testing)
