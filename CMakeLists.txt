# CMakeLists.txt - the crankdamp core for a project built with CMake
# (add_subdirectory, FetchContent or, after `cmake --install`,
# find_package(crankdamp)).  The top Makefile stays the primary build: the
# host CLI, the tests and the Cortex-M verification are there; this file
# builds only what a firmware or host application links, the core, and
# generates an engine's tables through the CLI (cmake/crankdamp.cmake).
#
#   crankdamp::core_f64, crankdamp::core_f32, crankdamp::core_q31
#       static libraries of core/crankdamp.c, one per number type; each
#       carries CD_NUM=... and core/ as PUBLIC usage requirements, so the
#       application and its tables are compiled under the same define
#   CRANKDAMP_KERNEL=m4f
#       core_f32 on a Cortex-M4F: fused multiply-adds and the assembly inner
#       kernels of port/cortex-m/cd_matvec4_m4f.S (as CRANKDAMP_KERNEL := m4f
#       in port/cortex-m/crankdamp.mk)
#   crankdamp_add_tables(TARGET ENGINE.ini)
#       cd_ENGINE.c/.h generated at build time and added to TARGET
#   CRANKDAMP_CLI
#       the host CLI that generates the tables; unset, it is built by the
#       top Makefile with the host compiler CRANKDAMP_HOST_CC
cmake_minimum_required(VERSION 3.20)

file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/tools/cli/version.h" _cd_version_line
     REGEX "^#define CD_VERSION \"")
string(REGEX REPLACE "^#define CD_VERSION \"([^\"]*)\".*" "\\1" _cd_version "${_cd_version_line}")
project(crankdamp VERSION ${_cd_version} LANGUAGES C)

include(GNUInstallDirs)

# PROJECT_IS_TOP_LEVEL needs CMake 3.21
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CRANKDAMP_TOP_LEVEL ON)
else()
  set(CRANKDAMP_TOP_LEVEL OFF)
endif()

set(CRANKDAMP_KERNEL "" CACHE STRING
    "inner kernels of the core: empty (the C loops) or m4f (core_f32 on a Cortex-M4F)")
set_property(CACHE CRANKDAMP_KERNEL PROPERTY STRINGS "" m4f)
option(CRANKDAMP_WERROR "warnings are errors in the core" ${CRANKDAMP_TOP_LEVEL})
option(CRANKDAMP_INSTALL "install rules for the core (find_package(crankdamp))" ${CRANKDAMP_TOP_LEVEL})

# the project's warnings (CD_WARN in the top Makefile); -Werror only when
# crankdamp is the top-level project, a consumer's compiler may warn more.
# -ffp-contract=off: the compiler fuses nothing, the only fused
# multiply-adds are the explicit ones of -DCD_FMA (port/cortex-m/cortex-m.mk)
set(CRANKDAMP_WARNINGS -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow
    -Wmissing-prototypes -Wstrict-prototypes -Wold-style-definition -Wcast-qual -Wundef)
if(CRANKDAMP_WERROR)
  list(APPEND CRANKDAMP_WARNINGS -Werror)
endif()

foreach(_cd_type f64:DOUBLE f32:FLOAT q31:FIXED)
  string(REPLACE ":" ";" _cd_pair "${_cd_type}")
  list(GET _cd_pair 0 _cd_sfx)
  list(GET _cd_pair 1 _cd_num)
  set(_cd_lib crankdamp_core_${_cd_sfx})
  add_library(${_cd_lib} STATIC core/crankdamp.c)
  add_library(crankdamp::core_${_cd_sfx} ALIAS ${_cd_lib})
  # libcrankdamp_f64.a ..., the names of `make install`; crankdamp::core_f64
  # once exported
  set_target_properties(${_cd_lib} PROPERTIES OUTPUT_NAME crankdamp_${_cd_sfx}
                                              EXPORT_NAME core_${_cd_sfx})
  target_compile_definitions(${_cd_lib} PUBLIC CD_NUM=CD_NUM_${_cd_num})
  target_include_directories(${_cd_lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/crankdamp>)
  target_compile_options(${_cd_lib} PRIVATE
    $<$<COMPILE_LANGUAGE:C>:${CRANKDAMP_WARNINGS} -ffp-contract=off>)
endforeach()

if(CRANKDAMP_KERNEL STREQUAL "m4f")
  # the kernel's defines select cd_matvec4_groups_f32, cd_blocks2_f32 and
  # cd_matvec_row_f32 in the core; CD_FMA is PUBLIC: the caller's float code
  # computes like the core
  enable_language(ASM)
  target_sources(crankdamp_core_f32 PRIVATE port/cortex-m/cd_matvec4_m4f.S)
  target_compile_definitions(crankdamp_core_f32
    PUBLIC CD_FMA
    PRIVATE CD_MATVEC4_GROUPS=cd_matvec4_groups_f32 CD_BLOCKS2=cd_blocks2_f32 CD_MATVEC_ROW=cd_matvec_row_f32)
elseif(NOT CRANKDAMP_KERNEL STREQUAL "")
  message(FATAL_ERROR "crankdamp: CRANKDAMP_KERNEL='${CRANKDAMP_KERNEL}' is not one of '' or m4f")
endif()

include(cmake/crankdamp.cmake)

if(CRANKDAMP_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS crankdamp_core_f64 crankdamp_core_f32 crankdamp_core_q31
          EXPORT crankdampTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB _cd_headers "${CMAKE_CURRENT_SOURCE_DIR}/core/*.h")
  # the API's headers: the core's internal parts (core/*_impl.h, included
  # once by crankdamp.c) are not installed
  list(FILTER _cd_headers EXCLUDE REGEX "_impl\\.h$")
  install(FILES ${_cd_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crankdamp)
  set(_cd_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/crankdamp)
  install(EXPORT crankdampTargets NAMESPACE crankdamp:: DESTINATION ${_cd_cmakedir})
  configure_package_config_file(cmake/crankdampConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/crankdampConfig.cmake
    INSTALL_DESTINATION ${_cd_cmakedir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/crankdampConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/crankdampConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/crankdampConfigVersion.cmake
                cmake/crankdamp.cmake
          DESTINATION ${_cd_cmakedir})
endif()
