# The Gatun ParaView 5.11 plugin: vtkGatunReader and vtkGatunWriter built against ParaView's own
# VTK and offered through server-manager XML. Configure the top level with
# -DGATUN_PARAVIEW_PLUGIN=ON in a build tree of its own (ParaView's VTK 9.2 and Debian's VTK 9.1
# cannot be found in one configure); see Plugin/README.md.
#
# The top level has already added vtkGatun/core (the static, position-independent gatun_core).

set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python ParaView's Python modules were built for")
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GatunFindParaView)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# A plugin is a shared library that ParaView dlopen()s; the module it carries is shared too.
set(BUILD_SHARED_LIBS ON)

# The "Gatun Volume" representation needs vtkGatunStreamingRayCaster in the vtkGatun module.
file(READ "${PROJECT_SOURCE_DIR}/vtkGatun/CMakeLists.txt" _gatun_module_cmake)
if(_gatun_module_cmake MATCHES "vtkGatunStreamingRayCaster"
    AND EXISTS "${PROJECT_SOURCE_DIR}/vtkGatun/vtkGatunStreamingRayCaster.h")
  set(GATUN_PLUGIN_VOLUME_MAPPER ON)
else()
  set(GATUN_PLUGIN_VOLUME_MAPPER OFF)
endif()
message(STATUS "Gatun plugin: \"Gatun Volume\" representation (vtkGatunStreamingRayCaster): ${GATUN_PLUGIN_VOLUME_MAPPER}")

# paraview_plugin_build() enters the directory holding paraview.plugin, which calls
# paraview_add_plugin(). The plugin lands in
#   <build>/lib/paraview-5.11/plugins/GatunPlugin/GatunPlugin.so
# beside its module library (libvtkGatun.so), the layout ParaView's own plugins use.
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/GatunPlugin/paraview.plugin"
  ENABLE_BY_DEFAULT ON
  PROVIDES_PLUGINS gatun_plugins
  REQUIRES_MODULES gatun_plugin_required_modules)
foreach(_module IN LISTS gatun_plugin_required_modules)
  if(NOT TARGET "${_module}")
    message(FATAL_ERROR "The Gatun plugin needs the ParaView/VTK module ${_module}, which was not found")
  endif()
endforeach()
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS ${gatun_plugins})

set(GATUN_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/GatunPlugin")

if(GATUN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
