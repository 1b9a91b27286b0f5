# An experiment device: its run results (summary.json, study rows) go through rmpkit::experiments' reporting. The
# human model's kernels and the transition metrics are compiled into the tests too, to be checked alone.
rmpkit_add_plugin(simulated_operator
  SOURCES simulated_operator.cpp operator_params.cpp operator_state.cpp human_operator.cpp human_model.cpp transitions.cpp
  TESTS test_simulated_operator.cpp test_human_model.cpp human_model.cpp
  LINK_LIBRARIES rmpkit::experiments)
