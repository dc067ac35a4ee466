# The C++ example, built inside the Gatun tree (Testing/CMakeLists.txt adds Examples/).
add_executable(GatunExample GatunExample.cxx)
target_link_libraries(GatunExample PRIVATE
  Gatun::vtkGatun VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral VTK::IOXML)

# Volume rendering while decoding: vtkGatunStreamingRayCaster in an offscreen render window.
add_executable(RenderGtn RenderGtn.cxx)
target_link_libraries(RenderGtn PRIVATE
  Gatun::vtkGatun VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral VTK::IOImage
  VTK::RenderingCore VTK::RenderingOpenGL2)
vtk_module_autoinit(TARGETS RenderGtn MODULES VTK::RenderingOpenGL2)
