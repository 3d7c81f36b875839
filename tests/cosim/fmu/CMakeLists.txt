# Test FMUs of loco-cosim's importer tests, built by tests/cosim/fmu/conftest.py:
#   cmake -S tests/cosim/fmu -B <cache> -DFMI_HEADERS=<fmpy/c-code> -DCOSIM_FMU_DIR=<cosim/fmu>
cmake_minimum_required(VERSION 3.16)
project(loco_cosim_test_fmus C)
set(FMI_HEADERS "" CACHE PATH "folder with fmi2Functions.h and fmi3Functions.h")
set(COSIM_FMU_DIR "" CACHE PATH "folder with fmi3_unsupported.h")
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
foreach(fmu typed2 typed3)
  add_library(${fmu} SHARED ${fmu}.c)
  target_include_directories(${fmu} PRIVATE ${FMI_HEADERS} ${COSIM_FMU_DIR})
  set_target_properties(${fmu} PROPERTIES PREFIX "" C_VISIBILITY_PRESET default)
endforeach()
