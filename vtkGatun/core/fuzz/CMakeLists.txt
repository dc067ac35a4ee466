# libFuzzer targets for the decoder, the round trip and the ray caster (clang only): cmake -DGATUN_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GATUN_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++")
endif()
add_executable(gatun_decode_fuzzer DecodeFuzzer.cpp)
target_compile_options(gatun_decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(gatun_decode_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(gatun_decode_fuzzer PRIVATE gatun_core)
target_compile_options(gatun_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined)

add_executable(gatun_fuzz_seeds MakeSeeds.cpp ../test/TestMeshes.cpp)
target_link_libraries(gatun_fuzz_seeds PRIVATE gatun_core)
target_link_options(gatun_fuzz_seeds PRIVATE -fsanitize=address,undefined)

# The lossless promise: meshes made from the input must come back bit for bit.
add_executable(gatun_roundtrip_fuzzer RoundTripFuzzer.cpp ../test/TestMeshes.cpp)
target_compile_options(gatun_roundtrip_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(gatun_roundtrip_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(gatun_roundtrip_fuzzer PRIVATE gatun_core)

# The ray caster against the float64 reference renderer on scenes made from the input.
add_executable(gatun_render_fuzzer RenderFuzzer.cpp ../test/ReferenceRenderer.cpp ../test/RenderMeshes.cpp
  ../test/ImageCompare.cpp)
target_compile_options(gatun_render_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(gatun_render_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(gatun_render_fuzzer PRIVATE gatun_core)
