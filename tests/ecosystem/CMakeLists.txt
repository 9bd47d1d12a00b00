# Outputs opened by the tools users open them with, not by our own reader: ParaView (pvpython:
# the Xdmf3 readers, the legacy XDMF reader, the H5Part reader) and meshio on the XDMF index of a
# real run, checked against the HDF5 files (h5py). Label `ecosystem`. scripts/test.sh installs
# what they need (paraview, python3-paraview, python3-h5py, python3-meshio, xvfb); without it
# they are reported as skipped (exit 77), never as passed.
set(ECO_DIR ${CMAKE_CURRENT_BINARY_DIR}/run)

add_test(NAME ecosystem.run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh $<TARGET_FILE:sph-run> ${PROJECT_SOURCE_DIR} ${ECO_DIR})
set_tests_properties(ecosystem.run PROPERTIES
  LABELS ecosystem FIXTURES_SETUP ecosystem_run TIMEOUT 300)

add_test(NAME ecosystem.paraview
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview.sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview_check.py
    ${ECO_DIR}/snapshots/snapshots.xmf)
set_tests_properties(ecosystem.paraview PROPERTIES
  LABELS ecosystem FIXTURES_REQUIRED ecosystem_run SKIP_RETURN_CODE 77 TIMEOUT 300)

add_test(NAME ecosystem.paraview_render
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview.sh --render
    ${CMAKE_CURRENT_SOURCE_DIR}/paraview_render.py ${ECO_DIR}/snapshots/snapshots.xmf
    ${ECO_DIR}/p.png)
set_tests_properties(ecosystem.paraview_render PROPERTIES
  LABELS ecosystem FIXTURES_REQUIRED ecosystem_run SKIP_RETURN_CODE 77 TIMEOUT 300)

# Debian's python3 (meshio and h5py are Debian packages), whatever python3 comes first on PATH.
find_program(SPH_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_SYSTEM_PYTHON)
  set(SPH_SYSTEM_PYTHON python3)
endif()
add_test(NAME ecosystem.meshio
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_tool.sh ${SPH_SYSTEM_PYTHON}
    ${CMAKE_CURRENT_SOURCE_DIR}/meshio_check.py ${ECO_DIR}/snapshots/snapshots.xmf)
set_tests_properties(ecosystem.meshio PROPERTIES
  LABELS ecosystem FIXTURES_REQUIRED ecosystem_run SKIP_RETURN_CODE 77 TIMEOUT 300)

# The FTLE field of sph-ftle (double gyre) opened by ParaView's XDMF reader.
add_test(NAME ecosystem.ftle
  COMMAND $<TARGET_FILE:sph-ftle> --double-gyre --epsilon 0.1 --t0 0 --window 15 --grid 200 100
    --out ${CMAKE_CURRENT_BINARY_DIR}/ftle)
set_tests_properties(ecosystem.ftle PROPERTIES
  LABELS ecosystem FIXTURES_SETUP ecosystem_ftle TIMEOUT 300)
add_test(NAME ecosystem.paraview_ftle
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview.sh ${CMAKE_CURRENT_SOURCE_DIR}/paraview_ftle_check.py
    ${CMAKE_CURRENT_BINARY_DIR}/ftle/ftle.xdmf)
set_tests_properties(ecosystem.paraview_ftle PROPERTIES
  LABELS ecosystem FIXTURES_REQUIRED ecosystem_ftle SKIP_RETURN_CODE 77 TIMEOUT 300)
