# QtTest suite, run through ctest. Adding a test is one line:
#   synergy_add_test(core/mocap/test_bvh.cpp LABELS core)
find_package(Qt6 REQUIRED COMPONENTS Core Test)

set(CMAKE_AUTOMOC ON)
# Per-test time limit; the sanitizer preset raises it (learning is several times slower there).
set(SYNERGY_TEST_TIMEOUT 600 CACHE STRING "ctest timeout per test, seconds")
set(SYNERGY_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(synergy_add_test source)
  cmake_parse_arguments(ARG "" "" "LABELS;LIBS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE synergy_core Qt6::Core Qt6::Test synergy_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    SYNERGY_SHARED_DATA_DIR="${SYNERGY_SHARED_DATA_DIR}"
    SYNERGY_TEST_DATA_DIR="${SYNERGY_TEST_DATA_DIR}"
    SYNERGY_CLI="$<TARGET_FILE:synergy>"
    SYNERGY_VERSION_FOR_TEST="${PROJECT_VERSION}"
    SYNERGY_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(${name} synergy)
  add_test(NAME ${name} COMMAND ${name})
  # One overall limit, ctest's: QtTest's own watchdog (300 s per test function by default)
  # would abort a long function, e.g. the GUI monkey test on a loaded machine, before it.
  math(EXPR timeout_ms "${SYNERGY_TEST_TIMEOUT} * 1000")
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${SYNERGY_TEST_TIMEOUT}
    ENVIRONMENT_MODIFICATION "QTEST_FUNCTION_TIMEOUT=set:${timeout_ms}")
endfunction()

synergy_add_test(core/mocap/test_rotation.cpp LABELS core)
synergy_add_test(core/mocap/test_bvh.cpp LABELS core)
synergy_add_test(core/mocap/test_gait.cpp LABELS core)
synergy_add_test(core/mocap/test_foot_contact.cpp LABELS core)
synergy_add_test(core/synergy/test_anechoic.cpp LABELS core)
synergy_add_test(core/synergy/test_learn.cpp LABELS core)
synergy_add_test(core/model/test_model.cpp LABELS core)
synergy_add_test(core/drive/test_oscillator.cpp LABELS core)
synergy_add_test(core/drive/test_guard.cpp LABELS core)
synergy_add_test(core/drive/test_phase_map.cpp LABELS core)
synergy_add_test(core/synthesis/test_synthesis.cpp LABELS core)
synergy_add_test(core/synthesis/test_propagation.cpp LABELS core)
synergy_add_test(core/synthesis/test_pose_batch.cpp LABELS core)
synergy_add_test(core/crowd/test_crowd.cpp LABELS core)
synergy_add_test(app/test_cli.cpp LABELS app)
synergy_add_test(app/test_golden.cpp LABELS app slow golden)
# Each case runs a whole command (evaluate: 15 styles to steady state); on a loaded machine one
# can take longer than QtTest's 5 minutes per function.
set_tests_properties(test_golden PROPERTIES ENVIRONMENT "QTEST_FUNCTION_TIMEOUT=1200000"
                                            TIMEOUT 1800)
if(SYNERGY_BUILD_GUI)
  target_compile_definitions(test_cli PRIVATE SYNERGY_TEST_RENDER)  # synergy render is built
endif()
if(SYNERGY_BUILD_GUI)
  synergy_add_test(widgets/test_about_panel.cpp LABELS widgets gui LIBS synergy_widgets)
  target_compile_definitions(test_about_panel PRIVATE SYNERGY_STUDIO="$<TARGET_FILE:synergy-studio>")
  add_dependencies(test_about_panel synergy-studio)
  synergy_add_test(widgets/test_plots.cpp LABELS widgets LIBS synergy_widgets)
  find_package(OpenCV REQUIRED COMPONENTS core videoio)
  synergy_add_test(widgets/test_studio.cpp LABELS widgets gui LIBS synergy_widgets ${OpenCV_LIBS})
  target_include_directories(test_studio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  synergy_add_test(widgets/test_monkey.cpp LABELS widgets gui LIBS synergy_widgets)
  synergy_add_test(widgets/test_crowd_view.cpp LABELS widgets LIBS synergy_widgets)
  synergy_add_test(widgets/test_bodies.cpp LABELS widgets gui LIBS synergy_widgets)
  synergy_add_test(widgets/test_walkthrough.cpp LABELS widgets gui LIBS synergy_widgets)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
    # Under ASan the GUI tests (and the studio test_about_panel starts) keep every shared library
    # loaded to the end: see keep_loaded.cpp. ASan must then be told that it is not first in the
    # preload list.
    add_library(synergy_keep_loaded SHARED keep_loaded.cpp)
    set_tests_properties(test_about_panel test_plots test_studio test_monkey test_crowd_view test_bodies test_walkthrough PROPERTIES ENVIRONMENT
      "LD_PRELOAD=$<TARGET_FILE:synergy_keep_loaded>;ASAN_OPTIONS=detect_leaks=1:verify_asan_link_order=0")
    foreach(t test_about_panel test_plots test_studio test_monkey test_crowd_view test_bodies test_walkthrough)
      add_dependencies(${t} synergy_keep_loaded)
    endforeach()
  endif()
endif()
synergy_add_test(core/mocap/test_asf_amc.cpp LABELS core)
synergy_add_test(core/crowd/test_navigation.cpp LABELS core)
synergy_add_test(core/crowd/test_simulation.cpp LABELS core)
synergy_add_test(core/crowd/test_stages.cpp LABELS core)
synergy_add_test(core/crowd/test_scenario.cpp LABELS core)
synergy_add_test(core/crowd/test_plan.cpp LABELS core)
# The glTF export read back with TinyGLTF's loader.
find_package(TinyGLTF 2.7 REQUIRED)
synergy_add_test(core/crowd/test_gltf.cpp LABELS core LIBS TinyGLTF::TinyGLTF)
synergy_add_test(core/util/test_save_failure.cpp LABELS core)
synergy_add_test(core/util/test_json_fields.cpp LABELS core)
