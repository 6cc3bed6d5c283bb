# The planning pipeline: config → scene/proxy → samples → backend → initial views → optimize →
# tour → trajectory → flights → outputs, with per-stage timing and summary.json.
set(_pipeline_deps "")
foreach(_dep reconplan_planning reconplan_proxy reconplan_trajectory reconplan_mission)
  if(TARGET ${_dep})
    list(APPEND _pipeline_deps ${_dep})
  endif()
endforeach()
reconplan_add_module(NAME pipeline LIBS ${_pipeline_deps})
