# Find ParaView 5.11 as Debian 12 ships it (paraview-dev), working around two packaging gaps.
#
# 1. ParaView's CMake exports list files that only python3-paraview installs (the vtkmodules/*.so
#    Python extensions, /usr/bin/pvpython3.11). CMake's export check stops find_package() with
#    "The imported target ... references the file ... but this file does not exist". python3-paraview
#    cannot be installed next to python3-vtk9 (they conflict), and the plugin uses none of those
#    files, so while ParaView is being found those particular errors are turned into one status line.
# 2. Wrapping the module for ParaView's client-server layer needs the wrap hierarchy files
#    (lib/<arch>/vtk/hierarchy/ParaView/*-hierarchy.txt) of every module it depends on; they also
#    come only with python3-paraview. Point the imported targets at an unpacked copy of that
#    package (GATUN_PARAVIEW_PYTHON_ROOT, see Plugin/README.md).
#
# Defines: ParaView and its VTK targets; GATUN_PARAVIEW_PYTHONPATH (the unpacked package's
# dist-packages, for pvbatch in the tests).

set(GATUN_PARAVIEW_PYTHON_ROOT "${CMAKE_BINARY_DIR}/python3-paraview" CACHE PATH
  "Root of an unpacked python3-paraview package (apt-get download python3-paraview && dpkg-deb -x python3-paraview_*.deb DIR); empty if python3-paraview is installed")

# (1) A message() that can swallow the "references the file ... does not exist" errors for files
# of python3-paraview, and passes everything else on unchanged.
set(_gatun_swallow_missing_pv_files OFF)
set(_gatun_swallowed_pv_files "")
function(message)
  # (Nested ifs: if() evaluates parenthesised terms before MATCHES sets CMAKE_MATCH_1.)
  if(_gatun_swallow_missing_pv_files AND ARGC GREATER 1 AND "${ARGV0}" STREQUAL "FATAL_ERROR"
      AND "${ARGV1}" MATCHES "references the file[ \n]+\"([^\"]+)\"[ \n]+but this file does not exist")
    set(_file "${CMAKE_MATCH_1}")
    if(_file MATCHES "/python3/dist-packages/" OR _file MATCHES "/bin/pvpython")
      set(_gatun_swallowed_pv_files "${_gatun_swallowed_pv_files};${_file}" PARENT_SCOPE)
      return()
    endif()
  endif()
  set(_mode "")
  set(_first 0)
  set(_modes FATAL_ERROR SEND_ERROR WARNING AUTHOR_WARNING DEPRECATION NOTICE STATUS VERBOSE
    DEBUG TRACE CHECK_START CHECK_PASS CHECK_FAIL CONFIGURE_LOG)
  if(ARGC GREATER 0 AND "${ARGV0}" IN_LIST _modes)
    set(_mode "${ARGV0}")
    set(_first 1)
  endif()
  set(_text "")
  if(ARGC GREATER _first)
    math(EXPR _last "${ARGC} - 1")
    foreach(_i RANGE ${_first} ${_last})
      string(APPEND _text "${ARGV${_i}}")
    endforeach()
  endif()
  _message(${_mode} "${_text}")
endfunction()

set(_gatun_swallow_missing_pv_files ON)
# The components keep the Qt client (and so Qt5 development files) out of the requirements.
find_package(ParaView 5.11 REQUIRED COMPONENTS
  RemotingCore RemotingServerManager RemotingViews RemotingApplication)
set(_gatun_swallow_missing_pv_files OFF)
list(REMOVE_DUPLICATES _gatun_swallowed_pv_files)
list(REMOVE_ITEM _gatun_swallowed_pv_files "")
list(LENGTH _gatun_swallowed_pv_files _gatun_n)
if(_gatun_n)
  message(STATUS "Gatun: ignored ${_gatun_n} ParaView export file(s) that only python3-paraview installs")
endif()
if(NOT ParaView_VERSION VERSION_GREATER_EQUAL 5.11 OR ParaView_VERSION VERSION_GREATER_EQUAL 5.12)
  message(FATAL_ERROR "Gatun's plugin is written for ParaView 5.11; found ${ParaView_VERSION}")
endif()

# (2) Wrap hierarchy files: repoint every imported module target whose hierarchy file is missing
# at the same file under GATUN_PARAVIEW_PYTHON_ROOT.
get_property(_gatun_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
set(_gatun_missing_hierarchy "")
foreach(_t IN LISTS _gatun_imported)
  get_property(_h TARGET "${_t}" PROPERTY INTERFACE_vtk_module_hierarchy)
  if(NOT _h OR EXISTS "${_h}")
    continue()
  endif()
  set(_alt "${GATUN_PARAVIEW_PYTHON_ROOT}${_h}")
  if(GATUN_PARAVIEW_PYTHON_ROOT AND EXISTS "${_alt}")
    set_property(TARGET "${_t}" PROPERTY INTERFACE_vtk_module_hierarchy "${_alt}")
  else()
    list(APPEND _gatun_missing_hierarchy "${_t}")
  endif()
endforeach()

# Without the hierarchy files the wrapper would silently skip every class (the plugin would load
# but offer nothing), so a missing set is an error here.
if(_gatun_missing_hierarchy)
  list(LENGTH _gatun_missing_hierarchy _gatun_n)
  if(NOT EXISTS "${GATUN_PARAVIEW_PYTHON_ROOT}/usr/lib")
    message(FATAL_ERROR
      "ParaView's wrap hierarchy files (for ${_gatun_n} modules, e.g. VTK::CommonCore) are missing; "
      "Debian ships them only in python3-paraview, which conflicts with python3-vtk9. Unpack it "
      "without installing it:\n"
      "  cd /tmp && apt-get download python3-paraview && dpkg-deb -x python3-paraview_*.deb ${GATUN_PARAVIEW_PYTHON_ROOT}\n"
      "and configure again (or set GATUN_PARAVIEW_PYTHON_ROOT to where it is unpacked).")
  endif()
  message(STATUS "Gatun: ${_gatun_n} ParaView/VTK modules have no wrap hierarchy file, even in "
    "${GATUN_PARAVIEW_PYTHON_ROOT} (fine unless vtkGatun depends on one of them): ${_gatun_missing_hierarchy}")
endif()

set(GATUN_PARAVIEW_PYTHONPATH "")
if(EXISTS "${GATUN_PARAVIEW_PYTHON_ROOT}/usr/${PARAVIEW_PYTHONPATH}/paraview/simple.py")
  set(GATUN_PARAVIEW_PYTHONPATH "${GATUN_PARAVIEW_PYTHON_ROOT}/usr/${PARAVIEW_PYTHONPATH}")
elseif(EXISTS "${ParaView_PREFIX_PATH}/${PARAVIEW_PYTHONPATH}/paraview/simple.py")
  set(GATUN_PARAVIEW_PYTHONPATH "${ParaView_PREFIX_PATH}/${PARAVIEW_PYTHONPATH}")
endif()
