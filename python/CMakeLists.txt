# The Python module: package hexembed (hexembed/__init__.py) around the extension hexembed._hexembed
# (pybind11 from Debian: pybind11-dev). Built into build/python/hexembed/, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import hexembed"
# finds it in the build tree; installed into <prefix>/${HEXEMBED_PYTHON_INSTALL_DIR}/hexembed.
set(HEXEMBED_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/hexembed)
# NO_EXTRAS: no link-time optimisation (the static libraries it links are not LTO objects, and GCC's LTO
# link warned about its serial LTRANS jobs) and no stripping.
pybind11_add_module(hexembed_python MODULE NO_EXTRAS module.cpp keywords.cpp hooks.cpp result.cpp)
target_link_libraries(hexembed_python PRIVATE hexembed::pipeline)
target_compile_definitions(hexembed_python PRIVATE HEXEMBED_VERSION="${PROJECT_VERSION}")
hexembed_warnings(hexembed_python)
set_target_properties(hexembed_python PROPERTIES OUTPUT_NAME _hexembed LIBRARY_OUTPUT_DIRECTORY
                                                 ${HEXEMBED_PYTHON_PACKAGE_DIR})
configure_file(hexembed/__init__.py ${HEXEMBED_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

install(TARGETS hexembed_python LIBRARY DESTINATION ${HEXEMBED_PYTHON_INSTALL_DIR}/hexembed)
install(FILES hexembed/__init__.py DESTINATION ${HEXEMBED_PYTHON_INSTALL_DIR}/hexembed)
