# Writes the QoS profile XML into a C++ header as one raw string literal.
file(READ ${IN} XML)
file(WRITE ${OUT} "// Generated from deploy/dds/btrl_profiles.xml; do not edit.\n#pragma once\n#include <cstring>\nnamespace btrl::dds {\ninline constexpr const char kBuiltinProfiles[] = R\"btrlxml(${XML})btrlxml\";\n}  // namespace btrl::dds\n")
