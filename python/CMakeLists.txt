# The Python package `intent`: two pybind11 extension modules over the static
# libraries, _intent (no LibTorch) and _intent_torch (priors and goal
# classifiers, imported on first use), and the pure-Python package around them.
# Built into build/<preset>/python/intent, which tests put on PYTHONPATH.

# Not in the sanitized build: the interpreter would have to preload the
# sanitizer runtimes before it could import an instrumented module.
if(INTENT_SANITIZE)
  return()
endif()

# Debian's interpreter, whose dist-packages hold numpy and pybind11 (a pyenv
# python3 earlier on PATH would not see them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
set(INTENT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The interpreter of the package's tests")

set(INTENT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/intent)
pybind11_add_module(_intent src/core_module.cpp src/bind_mdp.cpp src/bind_solver.cpp src/bind_irl.cpp src/bind_worlds.cpp
                    src/bind_planning.cpp src/bind_scenes.cpp)
target_link_libraries(_intent PRIVATE intent_planning intent_irl intent_worlds)
# intent.__march__: the instruction set the package was built for (INTENT_MARCH), which decides the last
# bits of floating-point results and so whether a shipped table made by a native build reproduces exactly.
target_compile_definitions(_intent PRIVATE INTENT_MARCH_NAME="${INTENT_MARCH}")
pybind11_add_module(_intent_torch src/torch_module.cpp src/bind_priors.cpp src/bind_goals.cpp src/bind_eval.cpp)
target_link_libraries(_intent_torch PRIVATE intent_eval opencv_imgproc)
target_precompile_headers(_intent_torch REUSE_FROM intent_goals)
set_target_properties(_intent _intent_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${INTENT_PYTHON_DIR})

# The package's Python files next to the modules.
set(INTENT_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(file IN LISTS INTENT_PYTHON_FILES)
  configure_file(intent/${file} ${INTENT_PYTHON_DIR}/${file} COPYONLY)
endforeach()

include(GNUInstallDirs)
set(INTENT_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/intent)
install(TARGETS _intent _intent_torch LIBRARY DESTINATION ${INTENT_PYTHON_INSTALL_DIR})
list(TRANSFORM INTENT_PYTHON_FILES PREPEND intent/)
install(FILES ${INTENT_PYTHON_FILES} DESTINATION ${INTENT_PYTHON_INSTALL_DIR})
