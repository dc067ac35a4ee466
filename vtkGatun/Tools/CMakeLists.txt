# The `gatun` command-line tool: compress, decompress, info, verify.
add_executable(gatun gatun.cxx RenderCommand.cxx)
# It speaks both VTK (reading .vtu/.vtk/Exodus, writing .vtu) and the core (in-memory round trips
# for `verify`, section sizes for `info`), so it links the module and the core directly.
target_link_libraries(gatun PRIVATE
  Gatun::vtkGatun
  gatun_core
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::CommonExecutionModel
  VTK::FiltersCore
  VTK::FiltersGeneral
  VTK::IOParallelXML
  VTK::IOLegacy
  VTK::IOXML
  VTK::IOExodus)
# `gatun render` (RenderCommand.cxx) writes its images with OpenImageIO.
include("${CMAKE_CURRENT_SOURCE_DIR}/GatunOpenImageIO.cmake")
target_link_libraries(gatun PRIVATE gatun_openimageio)
set_target_properties(gatun PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
# VTK's object factories (e.g. for the Exodus reader's dependencies) register through autoinit.
vtk_module_autoinit(TARGETS gatun MODULES VTK::IOLegacy VTK::IOXML VTK::IOExodus)
install(TARGETS gatun RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
