cmake_minimum_required(VERSION 3.18)
project(wecpipe_core LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

pybind11_add_module(_core cpp/bindings.cpp)
target_include_directories(_core PRIVATE cpp)
target_link_libraries(_core PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(_core PRIVATE -O3 -Wall -Wextra -fno-math-errno)
# The SPH pair loops gain about 20 % from the CPU's own instruction set (FMA, AVX): on by
# default, since pip builds the core on the machine that runs it; turn it off
# (-DWECPIPE_NATIVE=OFF, e.g. CMAKE_ARGS or scikit-build's cmake.define) for a wheel that
# must run on other CPUs.
option(WECPIPE_NATIVE "Tune the C++ core for this machine's CPU (-march=native)" ON)
if(WECPIPE_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" WECPIPE_HAVE_MARCH_NATIVE)
  if(WECPIPE_HAVE_MARCH_NATIVE)
    target_compile_options(_core PRIVATE -march=native)
  endif()
endif()
install(TARGETS _core DESTINATION wecpipe)
