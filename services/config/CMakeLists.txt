# btrl_config: sweep configs (protobuf text, idl/sweep_config.proto): parse with positions,
# defaults, validation naming the field, canonical text, and expansion into runs.
add_library(btrl_config sweep_config.cc run_spec.cc)
target_link_libraries(btrl_config PUBLIC btrl_proto btrl_common)

btrl_test(NAME config_test SOURCES sweep_config_test.cc run_spec_test.cc LIBS btrl_config)
