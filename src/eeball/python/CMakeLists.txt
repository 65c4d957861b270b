# eeball.native: Python bindings (pybind11) of the CNN engine, the patch extractor, the candidate
# stage and the NAO V6 kinematics (docs/python.md). Built into <build>/python/eeball/native/, where
# python/eeball/native/__init__.py finds it for the checkout (paths.build_dir()); cmake --install puts
# it and the eeball package into EEBALL_INSTALL_PYTHONDIR.
#
# The interpreter: Python_EXECUTABLE, else the checkout's .venv (./scripts/setup.sh), else the first
# python3 found; pybind11 from that environment (requirements.txt) or the system.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  set(Python_EXECUTABLE ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
find_package(Python 3.10 COMPONENTS Interpreter Development.Module)
if(Python_FOUND AND NOT DEFINED pybind11_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _eeball_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_eeball_pybind11_dir)
    set(pybind11_DIR ${_eeball_pybind11_dir} CACHE PATH "pybind11's CMake package (from ${Python_EXECUTABLE})")
  endif()
endif()
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.12 CONFIG)  # 2.12: the first with numpy 2
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "eeball.native not built: needs the Python headers (Debian python3-dev) and pybind11 "
                  "(requirements.txt); ./scripts/setup.sh installs both")
  return()
endif()
message(STATUS "eeball.native: Python ${Python_VERSION} (${Python_EXECUTABLE}), pybind11 ${pybind11_VERSION}")

# NO_EXTRAS: no LTO and no stripping (the static libraries are not LTO objects; a build minute saved)
set(EEBALL_NATIVE_SOURCES Module.cpp Cnn.cpp Perception.cpp Kinematics.cpp)
pybind11_add_module(eeball_native MODULE NO_EXTRAS ${EEBALL_NATIVE_SOURCES})
# compiled with hidden visibility (pybind11's rule for extension modules): the project's precompiled
# header, built without it, does not apply
set_source_files_properties(${EEBALL_NATIVE_SOURCES} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(eeball_native PRIVATE eeball_cnn eeball_perception eeball_sim_frames eeball_kinematics
                      eeball_infrastructure eeball_framework ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(eeball_native PRIVATE ${PROJECT_SOURCE_DIR}/src)
set(EEBALL_NATIVE_DIR ${PROJECT_BINARY_DIR}/python/eeball/native)
set_target_properties(eeball_native PROPERTIES OUTPUT_NAME _native LIBRARY_OUTPUT_DIRECTORY ${EEBALL_NATIVE_DIR})

set(EEBALL_INSTALL_PYTHONDIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages CACHE STRING
    "Where cmake --install puts the eeball Python package and eeball.native (relative: to the prefix)")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/eeball DESTINATION ${EEBALL_INSTALL_PYTHONDIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE PATTERN "lab" EXCLUDE)
install(TARGETS eeball_native LIBRARY DESTINATION ${EEBALL_INSTALL_PYTHONDIR}/eeball/native)
