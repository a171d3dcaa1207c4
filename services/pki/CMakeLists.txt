# btrl_pki: a sweep's DDS-Security PKI over OpenSSL (CA, identity certificates, signed governance
# and permissions, CRL) behind `btrl pki`. No Fast DDS here; services/common/dds_security uses it.
find_package(OpenSSL REQUIRED)
add_library(btrl_pki roles.cc access_documents.cc certificate_authority.cc pki_directory.cc)
target_link_libraries(btrl_pki PUBLIC btrl_common PRIVATE OpenSSL::Crypto)

btrl_test(NAME pki_test SOURCES pki_test.cc LIBS btrl_pki OpenSSL::Crypto)
