cmake_minimum_required(VERSION 3.25)

# The one version number: it reaches `--version`, packages and model provenance.
project(SynergyStudio VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Self-organized character animation from learned motion-capture synergies")

# The date of that version's release: the metainfo's <release> and the Debian changelog.
set(SYNERGY_RELEASE_DATE "2026-12-13")

include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SYNERGY_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SYNERGY_BUILD_GUI "Build widgets and the synergy-studio GUI (Qt6, VTK, OpenCV)" ON)
option(SYNERGY_BUILD_TESTS "Build the QtTest suite" ON)
option(SYNERGY_FUZZ "Build libFuzzer targets (clang only)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(SYNERGY_CCACHE ccache)
if(SYNERGY_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SYNERGY_CCACHE})
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(synergy_warnings INTERFACE)
target_compile_options(synergy_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SYNERGY_WERROR}>:-Werror>)

# A module's include root: a folder in the build tree holding one link, named like the module's
# source folder and pointing to it (build/<preset>/include-roots/synergy_mocap/mocap -> core/mocap).
# Sources write `#include "mocap/clip.h"`; only targets that link synergy_mocap get that root, so
# an include of a module a target does not link fails to compile ("No such file or directory").
# No source folder is an include root itself: core/ would show every module to every target.
function(synergy_include_root target source_dir)
  get_filename_component(name "${source_dir}" NAME)
  set(root "${CMAKE_BINARY_DIR}/include-roots/${target}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${source_dir}" "${root}/${name}" SYMBOLIC)
  target_include_directories(${target} PUBLIC "${root}")
endfunction()

# Qt's `signals`/`slots`/`emit` macros would clash with core names (Signals, ClipAnalysis::signals):
# Qt code uses Q_SIGNALS, Q_SLOTS and Q_EMIT.
add_compile_definitions(QT_NO_KEYWORDS)

# The shared data set (never copied into the repository); tests skip when it is absent.
get_filename_component(SYNERGY_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_subdirectory(core)
if(SYNERGY_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
# Install layout (resources, desktop entry, metainfo, icons, man pages) and the Debian package.
add_subdirectory(packaging)
include(packaging/cpack.cmake)

if(SYNERGY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SYNERGY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
