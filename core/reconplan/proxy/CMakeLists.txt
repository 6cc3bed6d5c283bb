# reconplan_proxy: the scene proxy and the height-map airspace of §4.1 (issue 4). GDAL reads DSM
# rasters; it is a private dependency, so nothing above this module sees GDAL headers.
find_package(GDAL CONFIG REQUIRED)
reconplan_add_module(NAME proxy PRIVATE_LIBS GDAL::GDAL)
