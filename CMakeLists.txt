# chairfit: one build for the C++ core.
#   native:  cmake -S . -B build/native -G Ninja && cmake --build build/native && ctest --test-dir build/native
#   wasm:    NODE_PATH=/usr/share/nodejs emcmake cmake -S . -B build/wasm -G Ninja && cmake --build build/wasm
# The core (wasm/src) is a plain static library that knows nothing of emscripten; wasm/bindings holds all
# emscripten code. Under emscripten the GoogleTest binary is also built to wasm and run under node.
cmake_minimum_required(VERSION 3.20)
project(chairfit LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(thirdparty INTERFACE)
if(EMSCRIPTEN)
  # Only symlinks to the header-only libraries: never -I/usr/include under em++ (TOOLCHAIN.md sec 3).
  set(TP_INC "${CMAKE_BINARY_DIR}/tp_include")
  file(MAKE_DIRECTORY "${TP_INC}")
  foreach(h glm tiny_gltf.h nlohmann stb_image.h stb_image_write.h stb)
    if(EXISTS "/usr/include/${h}" AND NOT EXISTS "${TP_INC}/${h}")
      file(CREATE_LINK "/usr/include/${h}" "${TP_INC}/${h}" SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(thirdparty SYSTEM INTERFACE "${TP_INC}")
else()
  find_package(glm REQUIRED)
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(thirdparty INTERFACE glm::glm nlohmann_json::nlohmann_json)
endif()
target_compile_definitions(thirdparty INTERFACE GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)

file(GLOB_RECURSE CHAIRFIT_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/wasm/src/*.cpp")
add_library(chairfit_core STATIC ${CHAIRFIT_SOURCES})
target_include_directories(chairfit_core PUBLIC wasm/include PRIVATE wasm/src)
target_link_libraries(chairfit_core PUBLIC thirdparty)
if(NOT MSVC)
  target_compile_options(chairfit_core PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

file(GLOB_RECURSE CHAIRFIT_TESTS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/native/*_test.cpp")
set(CHAIRFIT_TEST_DEFS
  CHAIRFIT_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/tests/fixtures"
  CHAIRFIT_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus"
  CHAIRFIT_DATA_DIR="${CMAKE_SOURCE_DIR}/public/data"
  CHAIRFIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CHAIRFIT_ANSUR_DIR="${CMAKE_SOURCE_DIR}/../shared/data/ansur")

if(EMSCRIPTEN)
  set(CF_FLAGS -fno-exceptions -msimd128 -flto)
  target_compile_options(chairfit_core PUBLIC ${CF_FLAGS})
  add_executable(chairfit_wasm wasm/bindings/bindings.cpp)
  target_link_libraries(chairfit_wasm PRIVATE chairfit_core)
  target_link_options(chairfit_wasm PRIVATE ${CF_FLAGS} --bind -O3
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createChairfitCore -sENVIRONMENT=web,worker
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sEXPORTED_FUNCTIONS=_malloc,_free
    -sEXPORTED_RUNTIME_METHODS=HEAPU8 -sFILESYSTEM=0)
  set_target_properties(chairfit_wasm PROPERTIES OUTPUT_NAME chairfit_core SUFFIX ".mjs"
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_SOURCE_DIR}/wasm/dist")

  # The native GoogleTest unit tests, built to wasm and run under node (catches 32-bit size_t and float
  # issues). The acceptance runs (tests/native/acceptance: the catalogue and the corpus x the reference
  # bodies) run once, natively: they exercise the same core through whole pipelines and would double the
  # suite's time in wasm. Node needs the real filesystem for fixtures: NODERAWFS.
  find_path(GTEST_SRC_DIR src/gtest-all.cc PATHS /usr/src/googletest/googletest NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(GTEST_SRC_DIR)
    add_library(gtest_wasm STATIC ${GTEST_SRC_DIR}/src/gtest-all.cc ${GTEST_SRC_DIR}/src/gtest_main.cc)
    target_include_directories(gtest_wasm SYSTEM PUBLIC ${GTEST_SRC_DIR}/include PRIVATE ${GTEST_SRC_DIR})
    target_compile_options(gtest_wasm PRIVATE -fno-exceptions)
    target_compile_definitions(gtest_wasm PUBLIC GTEST_HAS_EXCEPTIONS=0 GTEST_HAS_PTHREAD=0)
    set(CHAIRFIT_WASM_TESTS ${CHAIRFIT_TESTS})
    list(FILTER CHAIRFIT_WASM_TESTS EXCLUDE REGEX "/tests/native/acceptance/")
    add_executable(chairfit_tests_wasm ${CHAIRFIT_WASM_TESTS})
    target_link_libraries(chairfit_tests_wasm PRIVATE chairfit_core gtest_wasm)
    target_compile_definitions(chairfit_tests_wasm PRIVATE ${CHAIRFIT_TEST_DEFS})
    target_include_directories(chairfit_tests_wasm PRIVATE tests/native wasm/src)
    target_link_options(chairfit_tests_wasm PRIVATE ${CF_FLAGS} -O2 -sNODERAWFS=1 -sENVIRONMENT=node
      -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sEXIT_RUNTIME=1)
    set_target_properties(chairfit_tests_wasm PROPERTIES SUFFIX ".cjs")
  endif()
else()
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(chairfit_tests ${CHAIRFIT_TESTS})
  target_link_libraries(chairfit_tests PRIVATE chairfit_core GTest::gtest_main)
  target_compile_definitions(chairfit_tests PRIVATE ${CHAIRFIT_TEST_DEFS})
  target_include_directories(chairfit_tests PRIVATE tests/native wasm/src)
  include(GoogleTest)
  gtest_discover_tests(chairfit_tests DISCOVERY_TIMEOUT 60)
  # Native driver for `npm run bench` (native column) and debugging.
  add_executable(chairfit_native bench/native_bench.cpp)
  target_link_libraries(chairfit_native PRIVATE chairfit_core)
  # Runs the chair analysis or avatar import over a list of files: the native half of scripts/fuzz.mjs.
  add_executable(chairfit_fuzz_driver tools/fuzz_driver.cpp)
  target_link_libraries(chairfit_fuzz_driver PRIVATE chairfit_core)
  # Fits the body model half of data/body-calibration.json (developer tool, not run by the tests).
  add_executable(chairfit_fit_body_model tools/fit_body_model.cpp)
  target_link_libraries(chairfit_fit_body_model PRIVATE chairfit_core)
endif()
