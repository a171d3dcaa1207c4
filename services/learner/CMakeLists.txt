# btrl_learner: the learner service. run_server is transport-free (a run behind central
# inference); learner_service adapts it to DDS.
add_library(btrl_learner run_server.cc learner_service.cc)
target_link_libraries(btrl_learner PUBLIC btrl_train btrl_dds btrl_proto btrl_common)

btrl_test(NAME learner_test SOURCES run_server_test.cc LIBS btrl_learner)
