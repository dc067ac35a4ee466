# Tests of the ParaView plugin (label "plugin"), run in the plugin build tree:
#   ctest --test-dir <plugin build> -L plugin --output-on-failure
# GatunPlugin.Proxies needs no display. The pvbatch and GUI tests start an Xvfb of their own
# (Testing/Scripts/run_with_xvfb.sh; Debian's ParaView renders only through X).

set(_gatun_plugin_file "$<TARGET_FILE:GatunPlugin>")
set(_gatun_scratch "${CMAKE_CURRENT_BINARY_DIR}/scratch")

# (1) The server manager in-process: reader/writer proxies, factories, bit-exact round trips.
# The comparison helpers are the main test suite's (Testing/Common), compiled here against
# ParaView's VTK.
add_executable(TestGatunPluginProxies
  TestGatunPluginProxies.cxx
  "${PROJECT_SOURCE_DIR}/Testing/Common/GatunTestUtilities.cxx")
target_include_directories(TestGatunPluginProxies PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Common")
target_link_libraries(TestGatunPluginProxies PRIVATE
  Gatun::vtkGatun
  ParaView::RemotingApplication
  ParaView::RemotingServerManager
  ParaView::RemotingCore
  ParaView::RemotingViews
  VTK::CommonDataModel
  VTK::FiltersCore
  VTK::FiltersGeneral
  VTK::IOLegacy
  VTK::IOXML)
add_test(NAME GatunPlugin.Proxies
  COMMAND TestGatunPluginProxies "${_gatun_plugin_file}" "${_gatun_scratch}/proxies")

# (2) pvbatch: LoadPlugin, write a .gtn, OpenDataFile, volume render, SaveScreenshot, not blank.
# (3) the paraview GUI: starts with the plugin, opens a .gtn (--data), applies it, exits cleanly.
# Both need ParaView's Python modules (python3-paraview, unpacked: see GatunFindParaView.cmake)
# and an X display, which an Xvfb of the test's own provides.
find_program(GATUN_PVBATCH NAMES pvbatch HINTS "${ParaView_PREFIX_PATH}/bin"
  DOC "ParaView's pvbatch, for the plugin's pvbatch and GUI tests")
find_program(GATUN_PARAVIEW NAMES paraview HINTS "${ParaView_PREFIX_PATH}/bin"
  DOC "ParaView's GUI client, for the plugin's GUI smoke test")
find_program(GATUN_XVFB NAMES Xvfb DOC "Xvfb (package xvfb), for the rendering tests")
# Each rendering test under an Xvfb of its own (Testing/Scripts/run_with_xvfb.sh: no race for a
# display number with other jobs' servers, as with xvfb-run -a).
set(_gatun_x bash "${CMAKE_SOURCE_DIR}/Testing/Scripts/run_with_xvfb.sh")

set(_gatun_missing "")
foreach(_what IN ITEMS GATUN_PVBATCH GATUN_PARAVIEW GATUN_XVFB)
  if(NOT ${_what})
    string(APPEND _gatun_missing " ${_what}")
  endif()
endforeach()
if(NOT GATUN_PARAVIEW_PYTHONPATH)
  string(APPEND _gatun_missing " GATUN_PARAVIEW_PYTHONPATH(python3-paraview)")
endif()

if(_gatun_missing)
  # Registered anyway, failing with the reason, so a missing tool cannot pass for a passing test.
  message(WARNING "Gatun plugin: the pvbatch and GUI tests cannot run, missing:${_gatun_missing}")
  set(_gatun_display_tests GatunPlugin.Pvbatch GatunPlugin.GUI)
  if(GATUN_PLUGIN_VOLUME_MAPPER)
    list(APPEND _gatun_display_tests GatunPlugin.PvbatchGatunVolume GatunPlugin.GUIGatunVolume
      GatunPlugin.ExamplePvbatch GatunPlugin.BenchmarkSmoke GatunPlugin.ClientServer1 GatunPlugin.ClientServer2
      GatunPlugin.ClientServer2Pieces)
  endif()
  foreach(_test IN LISTS _gatun_display_tests)
    add_test(NAME ${_test} COMMAND sh -c "echo 'cannot run: missing${_gatun_missing}' >&2; exit 1")
    set_tests_properties(${_test} PROPERTIES LABELS plugin)
  endforeach()
else()
  add_test(NAME GatunPlugin.Pvbatch
    COMMAND ${_gatun_x}
      "${GATUN_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGatunPvbatch.py"
      "${_gatun_plugin_file}" "${_gatun_scratch}/pvbatch")
  add_test(NAME GatunPlugin.GUI
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/GUI/TestGatunGUI.sh"
      "${GATUN_PARAVIEW}" "${GATUN_PVBATCH}" "$<TARGET_FILE_DIR:GatunPlugin>" "${_gatun_scratch}/gui")
  set_tests_properties(GatunPlugin.Pvbatch GatunPlugin.GUI PROPERTIES
    ENVIRONMENT "PYTHONPATH=${GATUN_PARAVIEW_PYTHONPATH}"
    TIMEOUT 300)
  # (4) "Gatun Volume": vtkGatunStreamingRayCaster inside ParaView's volume representation,
  # compared with ParaView's Projected tetra rendering.
  if(GATUN_PLUGIN_VOLUME_MAPPER)
    add_test(NAME GatunPlugin.PvbatchGatunVolume
      COMMAND ${_gatun_x}
        "${GATUN_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGatunPvbatchVolume.py"
        "${_gatun_plugin_file}" "${_gatun_scratch}/pvbatch-gatun-volume")
    add_test(NAME GatunPlugin.GUIGatunVolume
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/GUI/TestGatunGUI.sh"
        "${GATUN_PARAVIEW}" "${GATUN_PVBATCH}" "$<TARGET_FILE_DIR:GatunPlugin>"
        "${_gatun_scratch}/gui-gatun-volume" "${CMAKE_CURRENT_SOURCE_DIR}/GUI/apply-gatun-volume.xml")
    # (5) The pvbatch example (Examples/ParaView), run as a user runs it.
    add_test(NAME GatunPlugin.ExamplePvbatch
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGatunExample.sh"
        "${GATUN_PVBATCH}" "${_gatun_plugin_file}"
        "${PROJECT_SOURCE_DIR}/Examples/ParaView/render_gtn_pvbatch.py"
        "${_gatun_scratch}/example-pvbatch")
    # The pvbatch benchmark against ParaView's own mappers, on a small mesh and image: every
    # representation renders with its mapper and draws something (the figures are not checked).
    add_test(NAME GatunPlugin.BenchmarkSmoke
      COMMAND ${_gatun_x}
        "${GATUN_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/BenchmarkGatunVolume.py"
        "${_gatun_plugin_file}" "${_gatun_scratch}/benchmark-smoke" --points 9 --sizes 120x90 --renders 2)
    set_tests_properties(GatunPlugin.BenchmarkSmoke PROPERTIES
      ENVIRONMENT "PYTHONPATH=${GATUN_PARAVIEW_PYTHONPATH}" LABELS plugin TIMEOUT 300)
    # (6) Client/server: pvserver with the plugin, one process and two MPI ranks, a Python client
    # (the system Python with ParaView's modules; Debian's unpacked pvpython crashes).
    find_program(GATUN_PVSERVER NAMES pvserver HINTS "${ParaView_PREFIX_PATH}/bin"
      DOC "ParaView's pvserver, for the plugin's client/server tests")
    find_program(GATUN_MPIEXEC NAMES mpiexec mpirun
      DOC "mpiexec (package openmpi-bin), for the two-rank client/server test")
    foreach(_ranks 1 2)
      set(_test GatunPlugin.ClientServer${_ranks})
      if(NOT GATUN_PVSERVER OR (_ranks GREATER 1 AND NOT GATUN_MPIEXEC))
        add_test(NAME ${_test} COMMAND sh -c
          "echo 'cannot run: pvserver or mpiexec (openmpi-bin) not found' >&2; exit 1")
      else()
        # The script runs itself under Testing/Scripts/run_with_xvfb.sh.
        add_test(NAME ${_test}
          COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/ClientServer/TestGatunClientServer.sh"
            "${GATUN_PVBATCH}" "${GATUN_PVSERVER}" "${GATUN_MPIEXEC}" "${_gatun_plugin_file}"
            ${_ranks} "${_gatun_scratch}/client-server-${_ranks}")
      endif()
      list(APPEND _gatun_client_server_tests ${_test})
    endforeach()
    # (7) A multi-piece file on two ranks: each reads and renders its share (pvserver with a
    # client, and pvbatch under mpiexec), compared with one process rendering the same file.
    if(GATUN_PVSERVER AND GATUN_MPIEXEC)
      add_test(NAME GatunPlugin.ClientServer2Pieces
        COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/ClientServer/TestGatunClientServer.sh"
          "${GATUN_PVBATCH}" "${GATUN_PVSERVER}" "${GATUN_MPIEXEC}" "${_gatun_plugin_file}"
          2 "${_gatun_scratch}/client-server-2-pieces" 4)
    else()
      add_test(NAME GatunPlugin.ClientServer2Pieces COMMAND sh -c
        "echo 'cannot run: pvserver or mpiexec (openmpi-bin) not found' >&2; exit 1")
    endif()
    list(APPEND _gatun_client_server_tests GatunPlugin.ClientServer2Pieces)
    set_tests_properties(GatunPlugin.PvbatchGatunVolume GatunPlugin.GUIGatunVolume
      GatunPlugin.ExamplePvbatch ${_gatun_client_server_tests} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${GATUN_PARAVIEW_PYTHONPATH}"
      TIMEOUT 300
      LABELS plugin)
  endif()
endif()
set_tests_properties(GatunPlugin.Proxies GatunPlugin.Pvbatch GatunPlugin.GUI PROPERTIES
  LABELS plugin)
set_tests_properties(GatunPlugin.Proxies PROPERTIES TIMEOUT 300)
