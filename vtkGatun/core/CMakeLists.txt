# gatun_core: the codec, the tetrahedron stream (and later the ray-casting engine). No VTK types.
find_package(zstd CONFIG QUIET)
find_path(GATUN_ZSTD_INCLUDE zstd.h REQUIRED)
find_library(GATUN_ZSTD_LIBRARY zstd REQUIRED)
find_path(GATUN_LZMA_INCLUDE lzma.h REQUIRED)
find_library(GATUN_LZMA_LIBRARY lzma REQUIRED)
find_package(glm CONFIG REQUIRED)

add_library(gatun_core STATIC
  src/ByteIO.cpp
  src/Checksum.cpp
  src/Container.cpp
  src/Mesh.cpp
  src/RangeCoder.cpp
  src/ApexCoder.cpp
  src/MetaSection.cpp
  src/StatsReport.cpp
  src/TetGeometry.cpp
  src/ResidualCoder.cpp
  src/GenericCompressor.cpp
  src/SurfaceCutBorder.cpp
  src/TetCutBorder.cpp
  src/MeshAnalysis.cpp
  src/ArrayCodec.cpp
  src/OrderCodec.cpp
  src/Encoder.cpp
  src/SectionCache.cpp
  src/TetStream.cpp
  src/Decoder.cpp
  src/PieceSplit.cpp
  src/PieceTable.cpp
  src/PieceMap.cpp
  src/PieceEncoder.cpp
  src/PieceDecoder.cpp
  src/PieceMerge.cpp
  src/render/Camera.cpp
  src/render/TransferFunction.cpp
  src/render/Optics.cpp
  src/render/TileCaster.cpp
  src/render/Bands.cpp
  src/render/StreamingRayCaster.cpp
  src/render/PieceRender.cpp
)
add_library(Gatun::core ALIAS gatun_core)
target_include_directories(gatun_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${GATUN_ZSTD_INCLUDE} ${GATUN_LZMA_INCLUDE})
find_package(Threads REQUIRED)
target_link_libraries(gatun_core PRIVATE ${GATUN_ZSTD_LIBRARY} ${GATUN_LZMA_LIBRARY} glm::glm)
target_link_libraries(gatun_core PUBLIC Threads::Threads)
target_compile_features(gatun_core PUBLIC cxx_std_17)
# Predictions are computed in floating point on both sides of the codec; a fused multiply-add in
# one build and not another would change a prediction and so the decoded bits. Forbid contraction.
target_compile_options(gatun_core PRIVATE -ffp-contract=off -Wall -Wextra)
# The core is position-independent (it goes into the VTK module's shared library), and there
# every call between its own functions would otherwise go through the PLT and never be inlined,
# since a shared library's symbols could be interposed. Nothing interposes them.
target_compile_options(gatun_core PRIVATE -fno-semantic-interposition)

if(GATUN_BUILD_TESTING)
  add_subdirectory(test)
endif()
if(GATUN_FUZZ)
  add_subdirectory(fuzz)
endif()
