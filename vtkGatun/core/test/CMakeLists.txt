find_package(GTest REQUIRED)
add_executable(gatun_core_tests
  TestMeshes.cpp
  CodecRoundTripTest.cpp
  CorruptionTest.cpp
  OpticsTest.cpp
  ReferenceRenderer.cpp
  RenderMeshes.cpp
  ImageCompare.cpp
  RenderTest.cpp
)
target_link_libraries(gatun_core_tests PRIVATE gatun_core GTest::gtest_main)
target_include_directories(gatun_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../src)

include(GoogleTest)
gtest_discover_tests(gatun_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
