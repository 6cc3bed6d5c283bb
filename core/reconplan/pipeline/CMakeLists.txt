# The planning pipeline: config → scene/proxy → samples → backend → initial views → optimize →
# tour → trajectory → flights → outputs, with per-stage timing and summary.json.
reconplan_add_module(NAME pipeline LIBS reconplan_planning reconplan_proxy reconplan_trajectory reconplan_mission)
