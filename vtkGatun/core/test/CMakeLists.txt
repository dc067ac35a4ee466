find_package(GTest REQUIRED)
add_executable(gatun_core_tests
  TestMeshes.cpp
  CodecRoundTripTest.cpp
  SectionCacheTest.cpp
  CorruptionTest.cpp
  PiecesTest.cpp
  PieceRenderTest.cpp
  OpticsTest.cpp
  CameraSpaceTest.cpp
  ReferenceRenderer.cpp
  RenderMeshes.cpp
  ImageCompare.cpp
  RenderTest.cpp
)
target_link_libraries(gatun_core_tests PRIVATE gatun_core GTest::gtest_main)
target_include_directories(gatun_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../src)

# RenderTest.cpp's RenderStream.* tests call gatun::renderStream. AUTO builds them as soon as a
# gatun_core source defines it (so the test binary links while the engine is being written);
# ON forces them (link errors until the engine exists), OFF leaves them out.
set(GATUN_RENDER_ENGINE_TESTS AUTO CACHE STRING "Build the renderStream tests: AUTO, ON or OFF")
set_property(CACHE GATUN_RENDER_ENGINE_TESTS PROPERTY STRINGS AUTO ON OFF)
set(_gatun_engine_tests OFF)
if(GATUN_RENDER_ENGINE_TESTS STREQUAL "AUTO")
  get_target_property(_gatun_core_sources gatun_core SOURCES)
  get_target_property(_gatun_core_dir gatun_core SOURCE_DIR)
  foreach(_src IN LISTS _gatun_core_sources)
    if(NOT IS_ABSOLUTE "${_src}")
      set(_src "${_gatun_core_dir}/${_src}")
    endif()
    if(_src MATCHES "\\.(cpp|cc|cxx)$" AND EXISTS "${_src}")
      file(STRINGS "${_src}" _hits REGEX "renderStream[ \t]*\\(")
      if(_hits)
        set(_gatun_engine_tests ON)
      endif()
    endif()
  endforeach()
elseif(GATUN_RENDER_ENGINE_TESTS)
  set(_gatun_engine_tests ON)
endif()
if(_gatun_engine_tests)
  target_compile_definitions(gatun_core_tests PRIVATE GATUN_HAVE_RENDER_ENGINE=1)
endif()
message(STATUS "Gatun: renderStream tests ${_gatun_engine_tests} (GATUN_RENDER_ENGINE_TESTS=${GATUN_RENDER_ENGINE_TESTS})")

include(GoogleTest)
gtest_discover_tests(gatun_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
