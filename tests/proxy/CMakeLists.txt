# Tests of the proxy module (issue 4). GDAL is linked directly so the DSM tests can write their
# own GeoTIFFs independently of the module's writer.
find_package(GDAL CONFIG REQUIRED)
file(GLOB _proxy_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
reconplan_add_test(NAME proxy SOURCES ${_proxy_tests} LIBS reconplan_proxy GDAL::GDAL)
