# Tests of this plugin live in tests/optimize/ (they drive it through the plugin registry).
reconplan_add_plugin(KIND optimizer NAME simplex
  SOURCES simplex_optimizer.cpp)
