# kindsl benchmark against Pinocchio. Configured and built by `kindsl bench`
# (kindsl/bench/build.py); it can be driven by hand too:
#   cmake -S src/kindsl/bench/cmake -B bench-out/build -DCMAKE_PREFIX_PATH=<site-packages>/cmeel.prefix \
#         -DKB_BENCHES=<file.cmake>
# The timing program (harness/bench_main.cpp; Pinocchio's algorithms in
# harness/pin_<function>.cpp, one file per timed function) is compiled once; every
# robot's executable links it with the objects of our generated code, which the
# driver compiles itself (so that it can time each compile and size each object)
# with the same -O3 -DNDEBUG. KB_FUNCTIONS (a list; default all) picks Pinocchio's
# files: each is tens of seconds of compiling, so a run timing fewer builds fewer.
cmake_minimum_required(VERSION 3.16)
project(kindsl_bench C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The same flags for everything, Pinocchio's algorithms included (compiled from
# its headers below); -march=native is never set here (the driver builds a
# separate, reported-apart variant of our code with it).
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

set(Boost_NO_WARN_NEW_VERSIONS ON)  # the wheel's Boost is newer than this CMake's FindBoost
find_package(pinocchio REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(Boost CONFIG REQUIRED COMPONENTS serialization)
message(STATUS "kindsl-bench: pinocchio ${pinocchio_VERSION} at ${pinocchio_DIR}")
message(STATUS "kindsl-bench: Eigen ${Eigen3_VERSION}, Boost ${Boost_VERSION}, urdfdom_headers ${urdfdom_headers_VERSION}")

set(KB_FUNCTIONS "rnea;crba;aba;fk;jac;rnea_derivatives;aba_derivatives" CACHE STRING "Pinocchio's timed functions to build")
foreach(fn IN LISTS KB_FUNCTIONS)
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/harness/pin_${fn}.cpp")
    message(FATAL_ERROR "KB_FUNCTIONS: no harness/pin_${fn}.cpp")
  endif()
endforeach()
# pinocchio::pinocchio_default defines PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION,
# which makes calls use the library's precompiled algorithms, built with the
# wheel's flags. The timed ones are instead instantiated in the pin_ files, with
# ours: the library's crba was up to 43% slower than the same code built here.
# Each pin_ file is a target of its own: per-source options of one shared target
# live in that target's flags file, on which all its objects depend, so a run
# with other KB_FUNCTIONS would compile every kept file again.
# The longest compiles first (aba_derivatives' ~130 s of CPU, aba's and rnea_derivatives'
# ~60, crba's ~45, ..., the main file's ~15), so that two jobs end together.
set(kb_pin_objects "")
foreach(fn aba_derivatives aba rnea_derivatives crba jac rnea fk)
  if(NOT fn IN_LIST KB_FUNCTIONS)
    continue()
  endif()
  add_library(kb_pin_${fn} OBJECT harness/pin_${fn}.cpp)
  target_include_directories(kb_pin_${fn} PRIVATE harness)
  target_compile_options(kb_pin_${fn} PRIVATE "-UPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")
  target_link_libraries(kb_pin_${fn} PUBLIC pinocchio::pinocchio_default)
  list(APPEND kb_pin_objects $<TARGET_OBJECTS:kb_pin_${fn}>)
endforeach()
add_library(kb_main OBJECT harness/bench_model.cpp harness/bench_main.cpp)
target_include_directories(kb_main PRIVATE harness)
target_link_libraries(kb_main PUBLIC pinocchio::pinocchio_default)

# kb_add_bench(NAME OBJECT...): one timing executable from prebuilt objects.
function(kb_add_bench name)
  set_source_files_properties(${ARGN} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  add_executable(${name} $<TARGET_OBJECTS:kb_main> ${kb_pin_objects} ${ARGN})
  target_link_libraries(${name} PRIVATE pinocchio::pinocchio_default)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endfunction()

if(KB_BENCHES)
  include(${KB_BENCHES})
endif()
