# The Python module's tests (pytest, Debian's /usr/bin/python3), one ctest per file, each in its own
# scratch folder. The notebooks' test executes examples/notebooks/ with nbconvert (label external).
set(FINFORGE_PYTEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "FINFORGE_BINARY=$<TARGET_FILE:finforge>"
                        "FINFORGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg")
foreach(name simulate errors sweep evolve materials export trials gil notebooks)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME python_${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${dir})
  set(labels python)
  if(name STREQUAL notebooks)
    list(APPEND labels external)
  endif()
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${FINFORGE_PYTEST_ENV}" LABELS "${labels}"
                       TIMEOUT 900)
endforeach()
