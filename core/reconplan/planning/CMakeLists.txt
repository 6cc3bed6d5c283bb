# reconplan_planning: what the engine needs around it — the engine session (scene → proxy →
# samples → heuristic → backend), initial camera networks (nadir grid, oblique grid, uniform) and
# the evaluation report of a view set (summary, coloured samples, histogram of h).
reconplan_add_module(NAME planning)
