# The plugin proper: the vtkGatun module, built unchanged from ../../vtkGatun against ParaView's
# VTK, plus the server-manager XML that turns its classes into ParaView proxies.
paraview_add_plugin(GatunPlugin
  VERSION "${PROJECT_VERSION}"
  REQUIRED_ON_SERVER
  XML_DOCUMENTATION OFF
  MODULES Gatun::vtkGatun
  MODULE_FILES "${PROJECT_SOURCE_DIR}/vtkGatun/vtk.module"
  SERVER_MANAGER_XML
    GatunReader.xml
    GatunWriter.xml)
