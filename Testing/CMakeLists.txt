# Gatun tests, generators, examples and benchmark. Added by the top-level CMakeLists.txt when the
# VTK module is enabled. Everything generated goes to the build tree (${GATUN_TEST_DATA}).
# IOParallel (vtkMultiBlockPLOT3DReader, for the combustor) and FiltersVerdict are not among the
# top-level's components. Finding them here creates the imported targets of their external
# dependencies (JsonCpp, MPI) in this directory only, while VTK's own targets, created at the top
# level, link to them: promote the ones this call creates to global so generation succeeds.
set(_gatun_ext_targets JsonCpp::JsonCpp MPI::MPI_C MPI::MPI_CXX)
set(_gatun_new_targets)
foreach(_t IN LISTS _gatun_ext_targets)
  if(NOT TARGET ${_t})
    list(APPEND _gatun_new_targets ${_t})
  endif()
endforeach()
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonSystem IOCore IOLegacy IOXML IOParallel
  IOExodus FiltersCore FiltersGeneral FiltersVerdict)
foreach(_t IN LISTS _gatun_new_targets)
  if(TARGET ${_t})
    set_target_properties(${_t} PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
endforeach()

set(GATUN_TEST_DATA "${CMAKE_BINARY_DIR}/Testing/Data")
set(GATUN_TEST_TEMP "${CMAKE_BINARY_DIR}/Testing/Temp")
file(MAKE_DIRECTORY "${GATUN_TEST_DATA}" "${GATUN_TEST_TEMP}")
# The NASA combustor lives next to the repository, never in it.
set(GATUN_COMBUSTOR_DIR "${CMAKE_SOURCE_DIR}/../shared/data/nasa-combustor"
  CACHE PATH "Directory holding combxyz.bin and combq.bin (the NASA combustion chamber)")
set(GATUN_SKIP_CODE 77)

# ---------------------------------------------------------------- helpers shared by all tests
add_library(gatunTestSupport STATIC
  Common/GatunTestUtilities.cxx
  Generators/MeshGenerators.cxx)
target_include_directories(gatunTestSupport PUBLIC
  "${CMAKE_SOURCE_DIR}/vtkGatun/core/test"
  "${CMAKE_CURRENT_SOURCE_DIR}/Common" "${CMAKE_CURRENT_SOURCE_DIR}/Generators")
target_link_libraries(gatunTestSupport PUBLIC
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOLegacy VTK::IOXML
  VTK::IOParallel VTK::FiltersCore VTK::FiltersGeneral)
target_compile_options(gatunTestSupport PRIVATE -Wall -Wextra)

add_executable(gatunGenerateMeshes Generators/GenerateMeshes.cxx)
target_link_libraries(gatunGenerateMeshes PRIVATE gatunTestSupport)
add_executable(gatunLoadCombustor Generators/LoadCombustor.cxx)
target_link_libraries(gatunLoadCombustor PRIVATE gatunTestSupport)

# ---------------------------------------------------------------- the meshes
# Must match gatuntest::MeshSpecs() (checked by the test gatun.meshes.list).
set(GATUN_TET_MESHES
  curv_small_f32 curv_small_f64 curv_medium_f32 curv_medium_f64
  tetgen_holed tetgen_cavity
  delaunay_small delaunay_medium delaunay_alpha
  edge_components edge_cavity_grid edge_nonmanifold_edge edge_nonmanifold_vertex
  edge_unused_points edge_duplicate_points edge_zero_volume edge_inverted edge_repeated_vertex
  edge_single_tet edge_empty edge_points_only edge_arrays edge_idtype_arrays)
set(GATUN_MEMORY_ONLY_MESHES edge_unnamed_array) # a .vtu cannot hold them
set(GATUN_LARGE_MESHES curv_large_f32 tetgen_holed_bench)
set(GATUN_NONTET_MESHES hex_grid_small edge_hexahedron edge_mixed_cells)

if(NOT TARGET Gatun::vtkGatun)
  message(STATUS "Gatun tests: the vtkGatun module is not built; only the generators are.")
  return()
endif()

# ---------------------------------------------------------------- test programs
add_library(gatunTestDriverSupport STATIC Cxx/GatunTestDriverUtilities.cxx)
target_include_directories(gatunTestDriverSupport PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_link_libraries(gatunTestDriverSupport PUBLIC gatunTestSupport Gatun::vtkGatun)

foreach(_exe TestGatunRoundTrip TestGatunComparators TestGatunNonTetrahedral TestGatunCorruption)
  add_executable(${_exe} Cxx/${_exe}.cxx)
  target_link_libraries(${_exe} PRIVATE gatunTestDriverSupport VTK::FiltersVerdict)
  target_compile_options(${_exe} PRIVATE -Wall -Wextra)
endforeach()
add_executable(gatunMeshCheck Cxx/GatunMeshCheck.cxx)
target_link_libraries(gatunMeshCheck PRIVATE gatunTestSupport VTK::IOExodus)

set(_gatun_cli "$<TARGET_FILE:gatun>")
set(_gatun_check "$<TARGET_FILE:gatunMeshCheck>")

# Every test runs under `timeout` as well as ctest's TIMEOUT: a hang is a failure, not a stall.
# `timeout` asks first (SIGTERM: Scripts/run_with_xvfb.sh then stops its X server) and kills 10 s
# later; ctest's own limit comes after that.
function(gatun_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "COMMAND;LABELS;FIXTURES;ENVIRONMENT" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  math(EXPR _ctest_timeout "${T_TIMEOUT} + 20")
  add_test(NAME ${name} COMMAND timeout --kill-after=10 ${T_TIMEOUT} ${T_COMMAND})
  set_tests_properties(${name} PROPERTIES
    TIMEOUT ${_ctest_timeout}
    SKIP_RETURN_CODE ${GATUN_SKIP_CODE}
    LABELS "${T_LABELS}")
  if(T_FIXTURES)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${T_FIXTURES}")
  endif()
  if(T_ENVIRONMENT)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
endfunction()

# ---------------------------------------------------------------- generated data (fixture)
add_test(NAME gatun.meshes.generate
  COMMAND gatunGenerateMeshes --out "${GATUN_TEST_DATA}" --work "${GATUN_TEST_TEMP}/tetgen")
set_tests_properties(gatun.meshes.generate PROPERTIES
  FIXTURES_SETUP gatun_meshes LABELS "generate" TIMEOUT 300)
add_test(NAME gatun.meshes.list
  COMMAND gatunGenerateMeshes --check-list
    ${GATUN_TET_MESHES} ${GATUN_MEMORY_ONLY_MESHES} ${GATUN_LARGE_MESHES} ${GATUN_NONTET_MESHES})
set_tests_properties(gatun.meshes.list PROPERTIES LABELS "generate")

gatun_add_test(gatun.comparators COMMAND $<TARGET_FILE:TestGatunComparators> LABELS "vtk")

# ---------------------------------------------------------------- VTK writer/reader round trips
# Each test has its own scratch directory: tests of one mesh run at the same time under ctest -j,
# and meshes made on the fly (TetGen) are generated into it.
function(gatun_vtk_scratch _dir)
  file(MAKE_DIRECTORY "${GATUN_TEST_TEMP}/${_dir}")
endfunction()
foreach(_mesh IN LISTS GATUN_TET_MESHES GATUN_MEMORY_ONLY_MESHES)
  gatun_vtk_scratch("vtk.${_mesh}.order")
  gatun_add_test(gatun.vtk.${_mesh}.order
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.order"
    LABELS "vtk")
  gatun_vtk_scratch("vtk.${_mesh}.noorder")
  gatun_add_test(gatun.vtk.${_mesh}.noorder
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.noorder" --no-order
    LABELS "vtk")
endforeach()
foreach(_mesh curv_medium_f32 delaunay_small edge_arrays)
  gatun_vtk_scratch("vtk.${_mesh}.nogeneric")
  gatun_add_test(gatun.vtk.${_mesh}.nogeneric
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.nogeneric" --no-generic
    LABELS "vtk")
endforeach()
foreach(_mesh IN LISTS GATUN_LARGE_MESHES)
  gatun_vtk_scratch("vtk.${_mesh}.order")
  gatun_add_test(gatun.vtk.${_mesh}.order
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.order" --quick
    LABELS "vtk;large" TIMEOUT 600)
  gatun_vtk_scratch("vtk.${_mesh}.noorder")
  gatun_add_test(gatun.vtk.${_mesh}.noorder
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.noorder" --quick --no-order
    LABELS "vtk;large" TIMEOUT 600)
endforeach()
# Multi-piece files through vtkGatunWriter / vtkGatunReader, with the shares of 2 and 3 processes.
foreach(_mesh curv_medium_f32 edge_unused_points edge_arrays tetgen_cavity)
  foreach(_order order noorder)
    gatun_vtk_scratch("vtk.${_mesh}.pieces.${_order}")
    set(_flag "")
    if(_order STREQUAL "noorder")
      set(_flag "--no-order")
    endif()
    gatun_add_test(gatun.vtk.${_mesh}.pieces.${_order}
      COMMAND $<TARGET_FILE:TestGatunRoundTrip> --mesh ${_mesh} --pieces 5 ${_flag}
        --temp "${GATUN_TEST_TEMP}/vtk.${_mesh}.pieces.${_order}"
      LABELS "vtk;pieces")
  endforeach()
endforeach()
gatun_vtk_scratch("vtk.combustor.pieces")
gatun_add_test(gatun.vtk.combustor.pieces
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --combustor "${GATUN_COMBUSTOR_DIR}" --pieces 8
      --temp "${GATUN_TEST_TEMP}/vtk.combustor.pieces"
  LABELS "vtk;combustor;pieces")
gatun_vtk_scratch("vtk.combustor.order")
gatun_add_test(gatun.vtk.combustor.order
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --combustor "${GATUN_COMBUSTOR_DIR}" --temp "${GATUN_TEST_TEMP}/vtk.combustor.order"
  LABELS "vtk;combustor")
gatun_vtk_scratch("vtk.combustor.noorder")
gatun_add_test(gatun.vtk.combustor.noorder
    COMMAND $<TARGET_FILE:TestGatunRoundTrip> --combustor "${GATUN_COMBUSTOR_DIR}" --temp "${GATUN_TEST_TEMP}/vtk.combustor.noorder" --no-order
  LABELS "vtk;combustor")

# ---------------------------------------------------------------- non-tetrahedral input
foreach(_mesh IN LISTS GATUN_NONTET_MESHES)
  gatun_add_test(gatun.nontet.${_mesh}.refuse
    COMMAND $<TARGET_FILE:TestGatunNonTetrahedral> refuse --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}"
    LABELS "vtk;nontet")
  gatun_add_test(gatun.nontet.${_mesh}.tetrahedralize
    COMMAND $<TARGET_FILE:TestGatunNonTetrahedral> tetrahedralize --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}"
    LABELS "vtk;nontet")
endforeach()
gatun_add_test(gatun.nontet.curv_small_f32.tetrahedralize_unchanged
  COMMAND $<TARGET_FILE:TestGatunNonTetrahedral> tetrahedralize --mesh curv_small_f32 --temp "${GATUN_TEST_TEMP}"
  LABELS "vtk;nontet")

# ---------------------------------------------------------------- corrupted files
target_link_libraries(TestGatunCorruption PRIVATE gatun_core)
foreach(_mesh edge_single_tet edge_points_only edge_arrays edge_nonmanifold_edge curv_small_f64)
  gatun_add_test(gatun.corrupt.${_mesh}
    COMMAND $<TARGET_FILE:TestGatunCorruption> --mesh ${_mesh} --temp "${GATUN_TEST_TEMP}"
    LABELS "corrupt")
endforeach()
gatun_add_test(gatun.corrupt.tetgen_cavity
  COMMAND $<TARGET_FILE:TestGatunCorruption> --mesh tetgen_cavity --temp "${GATUN_TEST_TEMP}"
    --spread 300 --positions 16
  LABELS "corrupt")
gatun_add_test(gatun.corrupt.curv_small_f32.noorder
  COMMAND $<TARGET_FILE:TestGatunCorruption> --mesh curv_small_f32 --temp "${GATUN_TEST_TEMP}" --no-order
  LABELS "corrupt")
foreach(_mesh edge_arrays curv_small_f32)
  gatun_add_test(gatun.cli.corrupt.${_mesh}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_corrupt.sh" ${_gatun_cli}
      "${GATUN_TEST_DATA}/${_mesh}.vtu" "${GATUN_TEST_TEMP}/cli-corrupt"
    LABELS "cli;corrupt" FIXTURES gatun_meshes)
endforeach()

# ---------------------------------------------------------------- the gatun CLI
foreach(_mesh IN LISTS GATUN_TET_MESHES)
  gatun_add_test(gatun.cli.${_mesh}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_roundtrip.sh" ${_gatun_cli} ${_gatun_check}
      "${GATUN_TEST_DATA}/${_mesh}.vtu" "${GATUN_TEST_TEMP}/cli"
    LABELS "cli" FIXTURES gatun_meshes)
endforeach()
foreach(_mesh curv_small_f64 tetgen_cavity)
  gatun_add_test(gatun.cli.${_mesh}.legacy_vtk
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_roundtrip.sh" ${_gatun_cli} ${_gatun_check}
      "${GATUN_TEST_DATA}/${_mesh}.vtu" "${GATUN_TEST_TEMP}/cli-legacy" --legacy
    LABELS "cli" FIXTURES gatun_meshes)
endforeach()
gatun_add_test(gatun.cli.curv_small_f32.exodus
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_exodus.sh" ${_gatun_cli} ${_gatun_check}
    "${GATUN_TEST_DATA}/curv_small_f32.vtu" "${GATUN_TEST_TEMP}/cli-exodus"
  LABELS "cli" FIXTURES gatun_meshes)
# Multi-piece files (format 2.0) through the CLI, the meshes with the awkward cases (unused points,
# non-manifold edges, several components, repeated vertices) and the combustor.
foreach(_mesh curv_medium_f32 tetgen_cavity edge_unused_points edge_nonmanifold_edge edge_components
        edge_repeated_vertex edge_single_tet edge_arrays)
  gatun_add_test(gatun.cli.${_mesh}.pieces
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_roundtrip.sh" ${_gatun_cli} ${_gatun_check}
      "${GATUN_TEST_DATA}/${_mesh}.vtu" "${GATUN_TEST_TEMP}/cli-pieces" --pieces 5
    LABELS "cli;pieces" FIXTURES gatun_meshes)
endforeach()
gatun_add_test(gatun.cli.render.pieces
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_render_pieces.sh" ${_gatun_cli} "${Python3_EXECUTABLE}"
    "${GATUN_TEST_DATA}/curv_medium_f32.vtu" "${GATUN_TEST_TEMP}/cli-render-pieces"
  LABELS "cli;pieces;render" FIXTURES gatun_meshes)
gatun_add_test(gatun.cli.combustor.pieces
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_roundtrip.sh" ${_gatun_cli} ${_gatun_check}
    "${GATUN_TEST_TEMP}/cli-combustor-pieces/combustor.vtu" "${GATUN_TEST_TEMP}/cli-combustor-pieces"
    --pieces 8 --combustor $<TARGET_FILE:gatunLoadCombustor> "${GATUN_COMBUSTOR_DIR}"
  LABELS "cli;combustor;pieces")
# The size cost and decode speed-up of pieces (run by hand on the combustor and the 1.08M grid:
# gatun_pieces_benchmark --combustor DIR --mesh curv_large_f32); ctest runs a small smoke run.
add_executable(gatun_pieces_benchmark Benchmarks/PiecesBenchmark.cxx)
target_link_libraries(gatun_pieces_benchmark PRIVATE gatunTestDriverSupport gatun_core)
gatun_add_test(gatun.benchmark.pieces.smoke
  COMMAND $<TARGET_FILE:gatun_pieces_benchmark> --mesh curv_small_f32 --pieces 1,2,8 --repeat 1
    --temp "${GATUN_TEST_TEMP}"
  LABELS "benchmark-smoke;pieces")
gatun_add_test(gatun.cli.combustor
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_roundtrip.sh" ${_gatun_cli} ${_gatun_check}
    "${GATUN_TEST_TEMP}/cli-combustor/combustor.vtu" "${GATUN_TEST_TEMP}/cli-combustor"
    --combustor $<TARGET_FILE:gatunLoadCombustor> "${GATUN_COMBUSTOR_DIR}"
  LABELS "cli;combustor")
foreach(_mesh IN LISTS GATUN_NONTET_MESHES)
  gatun_add_test(gatun.cli.${_mesh}.nontet
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/cli_nontet.sh" ${_gatun_cli} ${_gatun_check}
      "${GATUN_TEST_DATA}/${_mesh}.vtu" "${GATUN_TEST_TEMP}/cli-nontet"
    LABELS "cli;nontet" FIXTURES gatun_meshes)
endforeach()

# ---------------------------------------------------------------- Python
set(GATUN_PYTHONPATH "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
gatun_add_test(gatun.python.roundtrip
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGatunPython.py"
    --temp "${GATUN_TEST_TEMP}/python"
    --vtu "${GATUN_TEST_DATA}/curv_small_f64.vtu" "${GATUN_TEST_DATA}/tetgen_cavity.vtu"
          "${GATUN_TEST_DATA}/edge_arrays.vtu" "${GATUN_TEST_DATA}/edge_empty.vtu"
  LABELS "python" FIXTURES gatun_meshes
  ENVIRONMENT "PYTHONPATH=${GATUN_PYTHONPATH}")

# ---------------------------------------------------------------- examples
add_subdirectory("${CMAKE_SOURCE_DIR}/Examples" "${CMAKE_BINARY_DIR}/Examples")
gatun_add_test(gatun.example.cxx
  COMMAND $<TARGET_FILE:GatunExample> "${GATUN_TEST_TEMP}/example_cxx.gtn" LABELS "examples")
gatun_add_test(gatun.example.cxx.file
  COMMAND $<TARGET_FILE:GatunExample> "${GATUN_TEST_DATA}/tetgen_holed.vtu" "${GATUN_TEST_TEMP}/example_cxx_file.gtn"
  LABELS "examples" FIXTURES gatun_meshes)
gatun_add_test(gatun.example.python
  COMMAND /usr/bin/python3 "${CMAKE_SOURCE_DIR}/Examples/Python/gatun_example.py" "${GATUN_TEST_TEMP}/example_py.gtn"
  LABELS "examples;python" ENVIRONMENT "PYTHONPATH=${GATUN_PYTHONPATH}")
gatun_add_test(gatun.example.demo
  COMMAND bash "${CMAKE_SOURCE_DIR}/Examples/demo.sh" "${CMAKE_BINARY_DIR}" "${GATUN_TEST_TEMP}/demo" curv_medium_f32
  LABELS "examples")

# ---------------------------------------------------------------- benchmark
# Run by hand: Testing/Benchmarks/run_benchmark.sh BUILD_DIR (or build/bin/gatun_benchmark).
# ctest runs only a smoke run on two small meshes (label benchmark-smoke); the full benchmark is a
# ctest test only with -DGATUN_BENCHMARK_TEST=ON (label benchmark), never in the default run.
add_executable(gatun_benchmark Benchmarks/GatunBenchmark.cxx Benchmarks/ChildProcess.cxx)
target_link_libraries(gatun_benchmark PRIVATE gatunTestDriverSupport gatun_core)
target_compile_definitions(gatun_benchmark PRIVATE
  GATUN_DEFAULT_COMBUSTOR_DIR="${GATUN_COMBUSTOR_DIR}")
gatun_add_test(gatun.benchmark.smoke
  COMMAND $<TARGET_FILE:gatun_benchmark> --quick --temp "${GATUN_TEST_TEMP}/benchmark"
  LABELS "benchmark-smoke")
option(GATUN_BENCHMARK_TEST "Register the full benchmark as a ctest test (label benchmark)" OFF)
if(GATUN_BENCHMARK_TEST)
  gatun_add_test(gatun.benchmark
    COMMAND $<TARGET_FILE:gatun_benchmark> --combustor "${GATUN_COMBUSTOR_DIR}"
      --mesh tetgen_holed_bench --mesh curv_large_f32 --temp "${GATUN_TEST_TEMP}/benchmark"
    LABELS "benchmark" TIMEOUT 1800)
endif()

# ---------------------------------------------------------------- rendering
# vtkGatunStreamingRayCaster in a real vtkRenderWindow, which needs X: each test under an Xvfb
# of its own (Scripts/run_with_xvfb.sh: Xvfb picks a free display, so tests can run at once,
# also beside other jobs' X servers; it exits 77, skipped, when Xvfb is missing). `gatun render`
# needs no X at all.
set(_gatun_x bash "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/run_with_xvfb.sh")
add_executable(TestGatunStreamingRayCaster Cxx/TestGatunStreamingRayCaster.cxx)
target_link_libraries(TestGatunStreamingRayCaster PRIVATE
  gatunTestDriverSupport gatun_core VTK::CommonTransforms VTK::FiltersGeneral
  VTK::FiltersSources VTK::IOImage
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
target_compile_options(TestGatunStreamingRayCaster PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS TestGatunStreamingRayCaster
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
foreach(_check image engine vtk depth sampling colormaps reuse file errors)
  gatun_add_test(gatun.render.mapper.${_check}
    COMMAND ${_gatun_x} $<TARGET_FILE:TestGatunStreamingRayCaster> ${_check}
      --temp "${GATUN_TEST_TEMP}/render-${_check}"
    LABELS "render")
endforeach()
gatun_add_test(gatun.render.cli
  COMMAND $<TARGET_FILE:TestGatunStreamingRayCaster> cli --gatun ${_gatun_cli}
    --temp "${GATUN_TEST_TEMP}/render-cli"
  LABELS "render;cli")
gatun_add_test(gatun.example.render.cxx
  COMMAND ${_gatun_x} $<TARGET_FILE:RenderGtn> "${GATUN_TEST_TEMP}/example_render_cxx.png"
  LABELS "examples;render")
gatun_add_test(gatun.example.render.python
  COMMAND ${_gatun_x} /usr/bin/python3 "${CMAKE_SOURCE_DIR}/Examples/Python/render_gtn.py"
    "${GATUN_TEST_TEMP}/example_render_py.png"
  LABELS "examples;python;render" ENVIRONMENT "PYTHONPATH=${GATUN_PYTHONPATH}")
# vtkGatunReader's streaming-only output (no cells, field data naming the file) and the ray
# caster streaming the file it names (ParaView's "Gatun Volume" relies on both).
add_executable(TestGatunReaderStreaming Cxx/TestGatunReaderStreaming.cxx)
target_link_libraries(TestGatunReaderStreaming PRIVATE
  gatunTestDriverSupport VTK::FiltersCore VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
target_compile_options(TestGatunReaderStreaming PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS TestGatunReaderStreaming
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
gatun_add_test(gatun.render.reader_streaming
  COMMAND ${_gatun_x} $<TARGET_FILE:TestGatunReaderStreaming>
    --temp "${GATUN_TEST_TEMP}/render-reader-streaming"
  LABELS "render;vtk")

# ---------------------------------------------------------------- rendering benchmark
# The paper's Figures 8-9 and the speed-versus-error chart: run by hand with
# Testing/Benchmarks/run_render_benchmark.sh BUILD_DIR (under xvfb-run). ctest runs only a smoke
# run (curv_small_f32 at 128^2, --check: the figures are there and sane; no speed asserted).
add_executable(gatun_render_benchmark
  Benchmarks/RenderBenchmark.cxx
  Benchmarks/ChildProcess.cxx
  "${CMAKE_SOURCE_DIR}/vtkGatun/core/test/ReferenceRenderer.cpp")
target_include_directories(gatun_render_benchmark PRIVATE "${CMAKE_SOURCE_DIR}/vtkGatun/core/test")
target_link_libraries(gatun_render_benchmark PRIVATE
  gatunTestSupport Gatun::vtkGatun gatun_core gatun_openimageio
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
target_compile_options(gatun_render_benchmark PRIVATE -Wall -Wextra)
target_compile_definitions(gatun_render_benchmark PRIVATE
  GATUN_DEFAULT_COMBUSTOR_DIR="${GATUN_COMBUSTOR_DIR}")
vtk_module_autoinit(TARGETS gatun_render_benchmark
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
file(MAKE_DIRECTORY "${GATUN_TEST_TEMP}/render-benchmark")
gatun_add_test(gatun.render.benchmark.smoke
  COMMAND ${_gatun_x} $<TARGET_FILE:gatun_render_benchmark> --quick --check
    --temp "${GATUN_TEST_TEMP}/render-benchmark" --chart "${GATUN_TEST_TEMP}/render-benchmark/chart.png"
    --chart-size 128
  LABELS "benchmark-smoke;render" TIMEOUT 120)
