cmake_minimum_required(VERSION 3.16)
project(Gatun VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GATUN_ENABLE_VTK "Build the vtkGatun VTK module, its Python wrapping and the gatun tool" ON)
option(GATUN_SANITIZE "Build everything configured (the core, and with GATUN_ENABLE_VTK the VTK module and its tests) with AddressSanitizer + UBSan" OFF)
option(GATUN_FUZZ "Build the libFuzzer decoder target (needs clang)" OFF)
option(GATUN_PARAVIEW_PLUGIN "Build the ParaView plugin (separate build tree, against ParaView's VTK)" OFF)
option(GATUN_BUILD_TESTING "Build the tests" ON)

set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(GATUN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GATUN_BUILD_TESTING)
  enable_testing()
endif()

# The codec core: plain C++17, no VTK. Everything else stands on it.
add_subdirectory(vtkGatun/core)

if(GATUN_PARAVIEW_PLUGIN)
  add_subdirectory(Plugin)
elseif(GATUN_ENABLE_VTK)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's VTK")
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel IOCore IOLegacy IOXML IOExodus
    FiltersCore FiltersGeneral FiltersGeometry IOParallelXML WrappingPythonCore
    RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2 IOImage FiltersSources)
  set(BUILD_SHARED_LIBS ON)
  include(GNUInstallDirs)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/vtkGatun/vtk.module"
    REQUEST_MODULES Gatun::vtkGatun
    PROVIDES_MODULES gatun_modules
    ENABLE_TESTS OFF)
  vtk_module_build(
    MODULES ${gatun_modules}
    INSTALL_EXPORT GatunModules
    ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/gatun"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/gatun"
    LIBRARY_NAME_SUFFIX "0"
    VERSION "${PROJECT_VERSION}"
    SOVERSION "0")
  vtk_module_wrap_python(
    MODULES ${gatun_modules}
    TARGET Gatun::vtkGatunPythonModules
    WRAPPED_MODULES gatun_wrapped
    INSTALL_EXPORT GatunPython
    PYTHON_PACKAGE "vtkGatunPython"
    MODULE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/gatun"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    BUILD_STATIC OFF)
  add_subdirectory(vtkGatun/Tools)
  if(GATUN_BUILD_TESTING)
    add_subdirectory(Testing)
  endif()
endif()
