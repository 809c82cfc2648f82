add_library(qpole_config schema.cc toml_doc.cc)
target_link_libraries(qpole_config PUBLIC qpole_core PkgConfig::TOMLPP)
target_link_libraries(qpole_all INTERFACE qpole_config)

qpole_test(config_test SOURCES schema_test.cc toml_doc_test.cc LIBS qpole_config)
