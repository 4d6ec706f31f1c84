# The method: one library per module (synergy_util ... synergy_crowd) and synergy_core, all of
# them. Eigen, libsvm and small libraries only (nlohmann-json, TinyGLTF) — no Qt, VTK or OpenCV.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# JSON for model and scenario files: Debian's nlohmann-json3 (header-only, well kept), read
# through util's field walker (util/json_fields.h), written by model.cpp.
find_package(nlohmann_json 3.10 REQUIRED)
# glTF 2.0 export (crowd/gltf.cpp): Debian's TinyGLTF (2.7, a shared library there), which
# writes the JSON, the GLB container and the embedded buffer to the specification.
find_package(TinyGLTF 2.7 REQUIRED)
# Support vector regression for the phase-space maps: Debian's libsvm (3.24).
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)

# One static library per module, each linking only the modules it includes: PUBLIC where its
# headers include them, PRIVATE where only its sources do. With synergy_include_root (top-level
# CMakeLists.txt) a module sees the headers of no module above it, so a wrong-way include fails
# to compile. The modules from the bottom up (drive needs util only):
#   util <- mocap <- model <- synergy
#   util <- drive
#   body (the mannequin's geometry: Eigen only)
#   drive, mocap, model, synergy <- synthesis <- crowd (and body, for the glTF export)
function(synergy_core_module module)
  add_library(synergy_${module} STATIC ${ARGN})
  synergy_include_root(synergy_${module} ${CMAKE_CURRENT_SOURCE_DIR}/${module})
  target_link_libraries(synergy_${module} PRIVATE synergy_warnings)
  set_target_properties(synergy_${module} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

synergy_core_module(util
  util/error.cpp
  util/file_io.cpp
  util/json_fields.cpp
  util/worker_pool.cpp
  util/sha256.cpp
  util/resources.cpp
)
# The JSON field walker (util/json_fields.h) hides nlohmann_json behind its own classes.
target_link_libraries(synergy_util PUBLIC Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

synergy_core_module(mocap
  mocap/clip.cpp
  mocap/rotation.cpp
  mocap/text_reader.cpp
  mocap/bvh_reader.cpp
  mocap/bvh_writer.cpp
  mocap/asf_amc.cpp
  mocap/kinematics.cpp
  mocap/feet.cpp
  mocap/gait.cpp
  mocap/foot_contact.cpp
  mocap/signals.cpp
  mocap/analysis.cpp
  mocap/style_label.cpp
  mocap/load.cpp
)
# mocap/error.h names util's FileError.
target_link_libraries(synergy_mocap PUBLIC synergy_util Eigen3::Eigen)

synergy_core_module(model model/model.cpp)
# model.h names util's FieldError; model.cpp writes its JSON with nlohmann_json.
target_link_libraries(synergy_model PUBLIC synergy_mocap synergy_util Eigen3::Eigen
                                    PRIVATE nlohmann_json::nlohmann_json)

# The program version, for the provenance of learned models (and the front ends' --version).
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/synergy_version.h @ONLY)
add_library(synergy_version INTERFACE)
target_include_directories(synergy_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

synergy_core_module(synergy
  synergy/vaf.cpp
  synergy/anechoic.cpp
  synergy/baselines.cpp
  synergy/trials.cpp
  synergy/learn.cpp
)
target_link_libraries(synergy_synergy PUBLIC synergy_mocap synergy_model Eigen3::Eigen
                                      PRIVATE synergy_util synergy_version)

synergy_core_module(drive
  drive/oscillator.cpp
  drive/guard.cpp
  drive/phase_map.cpp
)
target_link_libraries(synergy_drive PUBLIC Eigen3::Eigen PRIVATE synergy_util ${LIBSVM_LIBRARY})
target_include_directories(synergy_drive SYSTEM PRIVATE ${LIBSVM_INCLUDE_DIR})

synergy_core_module(body body/mannequin.cpp)
target_link_libraries(synergy_body PUBLIC Eigen3::Eigen)

synergy_core_module(synthesis
  synthesis/synthesis.cpp
  synthesis/pose_batch.cpp
  synthesis/blend.cpp
  synthesis/propagation.cpp
  synthesis/evaluate.cpp
)
target_link_libraries(synergy_synthesis
  PUBLIC synergy_drive synergy_mocap synergy_model synergy_synergy Eigen3::Eigen)

synergy_core_module(crowd
  crowd/crowd_state.cpp
  crowd/setup.cpp
  crowd/sense.cpp
  crowd/plan.cpp
  crowd/steer.cpp
  crowd/social.cpp
  crowd/synthesize.cpp
  crowd/measure.cpp
  crowd/grid.cpp
  crowd/export.cpp
  crowd/gltf.cpp
  crowd/crowd_skate.cpp
  crowd/navigation.cpp
  crowd/scenario.cpp
  crowd/simulation.cpp
)
target_link_libraries(synergy_crowd
  PUBLIC synergy_body synergy_drive synergy_mocap synergy_model synergy_synthesis synergy_util Eigen3::Eigen
  PRIVATE TinyGLTF::TinyGLTF synergy_version)

# The whole method, for the front ends and the tests.
add_library(synergy_core INTERFACE)
target_link_libraries(synergy_core INTERFACE synergy_util synergy_mocap synergy_model synergy_synergy
                      synergy_drive synergy_body synergy_synthesis synergy_crowd synergy_version)

# The crowd runtime's hot code at -O3 and without errno from the maths functions (these files
# read errno nowhere): more avatar-steps a second (synergy bench runtime) with the same results
# to the bit, IEEE arithmetic either way (no -ffast-math).
# Only these files: elsewhere GCC 12's -O3 warns falsely (-Wrestrict in std::string's
# operator+, GCC bug 105329). Debug and sanitizer builds keep their own levels.
set(synergy_hot_options "$<$<CONFIG:Release,RelWithDebInfo>:-O3;-fno-math-errno>")
set_source_files_properties(
  drive/phase_map.cpp drive/oscillator.cpp drive/guard.cpp synthesis/synthesis.cpp
  synthesis/propagation.cpp crowd/simulation.cpp crowd/sense.cpp crowd/plan.cpp crowd/steer.cpp
  crowd/social.cpp crowd/synthesize.cpp crowd/measure.cpp crowd/crowd_state.cpp mocap/kinematics.cpp
  mocap/rotation.cpp mocap/signals.cpp
  PROPERTIES COMPILE_OPTIONS "${synergy_hot_options}")
# Posing in groups (and blending the style mixes) gives the same numbers as posing one avatar at
# a time (and Eigen's blend) only if its AVX2 build fuses no multiply and add
# (synthesis/pose_batch.h, synthesis/blend.h). Its lane vectors never cross a call that
# is not inlined, so the ABI note GCC gives for them (-Wpsabi) does not apply.
set_source_files_properties(synthesis/pose_batch.cpp synthesis/blend.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-Wno-psabi;${synergy_hot_options}")
