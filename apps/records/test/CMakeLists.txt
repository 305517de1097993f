# Tests of the experiment records, run stamps and OMPL benchmark logs.
rope_add_test(sim_run_stamp_test SOURCES run_stamp_test.cc DEPS rope::records)
rope_add_test(sim_ompl_benchmark_log_test SOURCES ompl_benchmark_log_test.cc DEPS rope::records)
rope_add_test(sim_experiment_test SOURCES experiment_test.cc DEPS rope::records)
