# Trajectory: B-spline path through the ordered views, rerouting until it is inside the airspace,
# and the split into flights by battery (issue 5).
reconplan_add_module(NAME trajectory)
