# Tests of rope::sim flight.
rope_add_test(sim_explorer_test SOURCES explorer_test.cc DEPS rope::sim rope_sim_testing TIMEOUT 300
  CONCURRENCY Explorer.SameMapWhateverTheThreadCount)
rope_add_test(sim_path_follower_test SOURCES path_follower_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_flight_faults_test SOURCES flight_faults_test.cc DEPS rope::sim rope_sim_testing TIMEOUT 900
  CONCURRENCY FlightFaults.MappingAlongsideFliesTheSameFlight)
rope_add_test(sim_flight_left_region_test SOURCES flight_left_region_test.cc DEPS rope::sim rope_sim_testing TIMEOUT 600)
rope_add_test(sim_flight_progress_test SOURCES flight_progress_test.cc DEPS rope::sim rope_sim_testing TIMEOUT 600)
