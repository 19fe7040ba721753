# The Python module `esv`: python/esv/ (the package) with the compiled part _esv beside it, in
# ${CMAKE_BINARY_DIR}/python/esv, so that PYTHONPATH=build/<preset>/python imports it.
pybind11_add_module(esv_python MODULE NO_EXTRAS esv_module.cpp)
set_target_properties(esv_python PROPERTIES OUTPUT_NAME _esv
                                            LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/esv)
target_link_libraries(esv_python PRIVATE esv_cli esv_warnings)
configure_file(esv/__init__.py ${CMAKE_BINARY_DIR}/python/esv/__init__.py COPYONLY)
