# The C++ example, built inside the Gatun tree (Testing/CMakeLists.txt adds Examples/).
add_executable(GatunExample GatunExample.cxx)
target_link_libraries(GatunExample PRIVATE
  Gatun::vtkGatun VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral VTK::IOXML)
