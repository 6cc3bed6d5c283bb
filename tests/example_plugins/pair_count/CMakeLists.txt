# An example heuristic in one folder: this file and pair_count.cpp are all it takes
# (docs/architecture.md, "Adding a plugin").
reconplan_add_plugin(KIND heuristic NAME pair_count
  SOURCES pair_count.cpp)
