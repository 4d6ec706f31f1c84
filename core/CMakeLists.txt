# synergy_core: the method. Eigen, libsvm and small libraries only — no Qt, VTK or OpenCV.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# JSON for model and scenario files: Debian's nlohmann-json3 (header-only, well kept).
find_package(nlohmann_json 3.10 REQUIRED)
# Support vector regression for the phase-space maps: Debian's libsvm (3.24).
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)

add_library(synergy_core STATIC
  mocap/clip.cpp
  mocap/rotation.cpp
  mocap/text_reader.cpp
  mocap/bvh_reader.cpp
  mocap/bvh_writer.cpp
  mocap/asf_amc.cpp
  mocap/kinematics.cpp
  mocap/feet.cpp
  mocap/gait.cpp
  mocap/signals.cpp
  mocap/analysis.cpp
  mocap/style_label.cpp
  mocap/load.cpp
  synergy/vaf.cpp
  synergy/anechoic.cpp
  synergy/baselines.cpp
  synergy/trials.cpp
  synergy/learn.cpp
  drive/oscillator.cpp
  drive/guard.cpp
  drive/phase_map.cpp
  model/model.cpp
  synthesis/synthesis.cpp
  synthesis/pose_batch.cpp
  synthesis/propagation.cpp
  synthesis/evaluate.cpp
  crowd/crowd.cpp
  crowd/grid.cpp
  crowd/export.cpp
  crowd/navigation.cpp
  crowd/scenario.cpp
  crowd/simulation.cpp
  util/error.cpp
  util/file_io.cpp
  util/worker_pool.cpp
  util/sha256.cpp
  util/resources.cpp
)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/synergy_version.h @ONLY)
target_include_directories(synergy_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(synergy_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json ${LIBSVM_LIBRARY} synergy_warnings)
target_include_directories(synergy_core SYSTEM PRIVATE ${LIBSVM_INCLUDE_DIR})
set_target_properties(synergy_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The crowd runtime's hot code at -O3 and without errno from the maths functions (these files
# read errno nowhere): about 10 % more avatar-steps a second (synergy bench runtime, docs/drive.md,
# session 16) with the same results to the bit, IEEE arithmetic either way (no -ffast-math).
# Only these files: elsewhere GCC 12's -O3 warns falsely (-Wrestrict in std::string's
# operator+, GCC bug 105329). Debug and sanitizer builds keep their own levels.
set(synergy_hot_options "$<$<CONFIG:Release,RelWithDebInfo>:-O3;-fno-math-errno>")
set_source_files_properties(
  drive/phase_map.cpp drive/oscillator.cpp drive/guard.cpp synthesis/synthesis.cpp
  synthesis/propagation.cpp crowd/crowd.cpp crowd/simulation.cpp mocap/kinematics.cpp
  mocap/rotation.cpp mocap/signals.cpp
  PROPERTIES COMPILE_OPTIONS "${synergy_hot_options}")
# Posing in groups gives the same numbers as posing one avatar at a time only if its AVX2 build
# fuses no multiply and add (synthesis/pose_batch.h). Its lane vectors never cross a call that
# is not inlined, so the ABI note GCC gives for them (-Wpsabi) does not apply.
set_source_files_properties(synthesis/pose_batch.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-Wno-psabi;${synergy_hot_options}")
