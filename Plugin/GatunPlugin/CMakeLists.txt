# The plugin proper: the vtkGatun module, built unchanged from ../../vtkGatun against ParaView's
# VTK, plus the server-manager XML that turns its classes into ParaView proxies.
#
# With GATUN_PLUGIN_VOLUME_MAPPER (set in ../CMakeLists.txt when the module has
# vtkGatunStreamingRayCaster) the plugin also builds its ParaView-only module (Representation/:
# vtkGatunVolumeRepresentation, and vtkSMGatunReaderProxy, the reader's proxy) and offers the
# ray caster as the "Gatun Volume" representation of unstructured grids.
set(_gatun_modules Gatun::vtkGatun)
set(_gatun_module_files "${PROJECT_SOURCE_DIR}/vtkGatun/vtk.module")
set(_gatun_xmls GatunWriter.xml)
if(GATUN_PLUGIN_VOLUME_MAPPER)
  # The reader's proxy class (vtkSMGatunReaderProxy) lives in the ParaView-only module.
  list(APPEND _gatun_xmls GatunReader.xml)
else()
  # Without that module: the same proxy as a plain source proxy.
  file(READ GatunReader.xml _gatun_reader_xml)
  string(REPLACE "GatunReaderProxy" "SourceProxy" _gatun_reader_xml "${_gatun_reader_xml}")
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/GatunReader.xml" "${_gatun_reader_xml}")
  list(APPEND _gatun_xmls "${CMAKE_CURRENT_BINARY_DIR}/GatunReader.xml")
endif()
if(GATUN_PLUGIN_VOLUME_MAPPER)
  list(APPEND _gatun_modules Gatun::vtkGatunParaView)
  list(APPEND _gatun_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module")
  list(APPEND _gatun_xmls GatunRepresentation.xml)
endif()

paraview_add_plugin(GatunPlugin
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_SERVER
  XML_DOCUMENTATION OFF
  MODULES ${_gatun_modules}
  MODULE_FILES ${_gatun_module_files}
  SERVER_MANAGER_XML ${_gatun_xmls})
