# Tests of this plugin live in tests/optimize/ (they link reconplan_optimizer_nlopt_obj).
reconplan_add_plugin(KIND optimizer NAME nlopt
  SOURCES nlopt_search.cpp nlopt_optimizer.cpp
  LIBS NLopt::nlopt)
