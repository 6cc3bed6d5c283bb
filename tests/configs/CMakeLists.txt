# Every config in configs/ is loaded (with its base chain) and validated against all schemas,
# including the plugins' — so the test needs every plugin built.
reconplan_add_test(NAME configs SOURCES configs_test.cpp LIBS reconplan_pipeline)
get_property(_plugins GLOBAL PROPERTY RECONPLAN_PLUGIN_TARGETS)
if(_plugins)
  add_dependencies(test_configs ${_plugins})
endif()
