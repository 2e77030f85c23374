# The Python package `finforge` (docs/commands.md, "From Python"): pybind11 over the same libraries as the command
# line. Built into build/python/finforge/ (PYTHONPATH=build/python), installed by `cmake --install`.
# NO_EXTRAS: no link-time optimisation (a slow serial link on 2 cores; nothing here is hot).
pybind11_add_module(finforge_python NO_EXTRAS module.cpp gil.cpp json_convert.cpp bind_sim.cpp bind_evolve.cpp
                    bind_materials.cpp bind_export.cpp bind_trials.cpp)
target_link_libraries(finforge_python PRIVATE finforge_pipeline)
set(FINFORGE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/finforge)
set_target_properties(finforge_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${FINFORGE_PYTHON_DIR})
configure_file(finforge/__init__.py ${FINFORGE_PYTHON_DIR}/__init__.py COPYONLY)
# Where Python itself installs local packages (Debian: /usr/local/lib/python3.11/dist-packages, on its
# path; not /usr/lib/python3/dist-packages, which belongs to dpkg).
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE FINFORGE_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(FINFORGE_PYTHON_INSTALL_DIR ${FINFORGE_PYTHON_SITE} CACHE PATH "Where `cmake --install` puts the finforge package")
install(TARGETS finforge_python LIBRARY DESTINATION ${FINFORGE_PYTHON_INSTALL_DIR}/finforge)
install(FILES finforge/__init__.py DESTINATION ${FINFORGE_PYTHON_INSTALL_DIR}/finforge)
