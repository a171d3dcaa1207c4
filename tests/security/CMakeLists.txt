# DDS-Security on Fast DDS 2.9 with identities from `btrl pki` (services/pki): authentication,
# access control, encryption, expiry and revocation (DDS domain 230), and the cost of security
# on batched transitions (domain 231). Shared memory and loopback only.
set(BTRL_SECURITY_PROFILES "BTRL_PROFILES_XML=\"${PROJECT_SOURCE_DIR}/deploy/dds/btrl_profiles.xml\"")

btrl_test(NAME dds_security_test SOURCES dds_security_test.cc
  LIBS btrl_dds_security btrl_pki btrl_dds_types LABELS heavy TIMEOUT 120)
if(TARGET dds_security_test)
  target_compile_definitions(dds_security_test PRIVATE ${BTRL_SECURITY_PROFILES})
endif()

# The bench: run it by hand for the figures (`dds_security_bench --samples 20000`); ctest runs a
# short version that fails if either mode loses samples.
add_executable(dds_security_bench dds_security_bench.cc)
target_link_libraries(dds_security_bench PRIVATE btrl_dds_security btrl_pki btrl_dds_types)
target_compile_definitions(dds_security_bench PRIVATE ${BTRL_SECURITY_PROFILES})
if(BTRL_BUILD_TESTS)
  add_test(NAME dds_security_bench COMMAND dds_security_bench --samples 3000)
  set_tests_properties(dds_security_bench PROPERTIES LABELS "heavy" TIMEOUT 120)
endif()

# `btrl pki` from the command line (no DDS).
if(BTRL_BUILD_TESTS)
  add_test(NAME pki_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pki_cli.sh $<TARGET_FILE:btrl>)
  set_tests_properties(pki_cli PROPERTIES LABELS "unit" TIMEOUT 60)
endif()

# A whole sweep with security on (`btrl up --dds-security`), domain 232.
if(BTRL_BUILD_TESTS)
  add_test(NAME secure_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_sweep.sh $<TARGET_FILE:btrl>)
  set_tests_properties(secure_sweep PROPERTIES LABELS "heavy" TIMEOUT 300
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
endif()
