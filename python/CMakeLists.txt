# The Python module (docs/python.md): `import kousen` from build/python, or installed with
# `cmake --install build --component python` into the user's site-packages.
# Debian's Python: the one scripts/setup.sh installs NumPy and pytest for (a pyenv or venv
# python3 earlier in PATH has neither); -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or Python 3 not found: no Python module (scripts/setup.sh installs them)")
  return()
endif()
pybind11_add_module(kousen_python NO_EXTRAS kousen_module.cpp)
target_link_libraries(kousen_python PRIVATE kousen_core fmt::fmt)
set_target_properties(kousen_python PROPERTIES OUTPUT_NAME kousen
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
execute_process(COMMAND ${Python3_EXECUTABLE} -m site --user-site
  OUTPUT_VARIABLE KOUSEN_USER_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(KOUSEN_PYTHON_INSTALL_DIR "${KOUSEN_USER_SITE}" CACHE PATH
  "Where `cmake --install build --component python` puts the module (the user's site-packages)")
install(TARGETS kousen_python LIBRARY DESTINATION ${KOUSEN_PYTHON_INSTALL_DIR}
  COMPONENT python EXCLUDE_FROM_ALL)
set(KOUSEN_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(KOUSEN_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
