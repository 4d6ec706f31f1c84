# Install layout beyond the two programs (app/CMakeLists.txt installs those): bundled resources,
# desktop entry, AppStream metainfo, icons, man pages, bash completion and the Debian doc files.
# Components: Resources, Desktop, Manual, Documentation (and Runtime for the programs).
# The programs look for their resources at <bindir>/../share/synergy-studio (util/resources.h),
# so the data directory is fixed relative to the binaries rather than taken from a cache variable.
set(SYNERGY_APP_ID io.github.synergy_studio.SynergyStudio)
set(SYNERGY_DATA_DESTINATION share/synergy-studio)
if(NOT CMAKE_INSTALL_BINDIR STREQUAL "bin")
  message(FATAL_ERROR "CMAKE_INSTALL_BINDIR must be bin: the programs find ${SYNERGY_DATA_DESTINATION} as <bindir>/..")
endif()
set(SYNERGY_PROJECT_URL "" CACHE STRING
    "Public web address of the project (https://...): adds the homepage and screenshots to the metainfo")

# Resources: the default model and the scenarios.
install(FILES ${PROJECT_SOURCE_DIR}/resources/models/default.synergy.json
        DESTINATION ${SYNERGY_DATA_DESTINATION}/models COMPONENT Resources)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/scenarios/
        DESTINATION ${SYNERGY_DATA_DESTINATION}/scenarios COMPONENT Resources FILES_MATCHING PATTERN "*.json")

set(out ${CMAKE_CURRENT_BINARY_DIR})

# Documentation: the Debian copyright and changelog files, the README, the user guide and docs.
set(docdir ${CMAKE_INSTALL_DATADIR}/doc/synergy-studio)
find_program(SYNERGY_GZIP gzip REQUIRED)
# The changelog's date (RFC 2822) from SYNERGY_RELEASE_DATE; the weekday by Sakamoto's method.
string(REGEX MATCH "^([0-9]+)-([0-9]+)-([0-9]+)$" ymd "${SYNERGY_RELEASE_DATE}")
if(NOT ymd)
  message(FATAL_ERROR "SYNERGY_RELEASE_DATE must be YYYY-MM-DD, got '${SYNERGY_RELEASE_DATE}'")
endif()
math(EXPR y "${CMAKE_MATCH_1}")
math(EXPR m "${CMAKE_MATCH_2}")
math(EXPR d "${CMAKE_MATCH_3}")
math(EXPR m0 "${m} - 1")
set(offsets 0 3 2 5 0 3 5 1 4 6 2 4)
set(weekdays Sun Mon Tue Wed Thu Fri Sat)
set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(GET offsets ${m0} t)
if(m LESS 3)
  math(EXPR y "${y} - 1")
endif()
math(EXPR dow "(${y} + ${y} / 4 - ${y} / 100 + ${y} / 400 + ${t} + ${d}) % 7")
list(GET weekdays ${dow} weekday)
list(GET months ${m0} month)
set(SYNERGY_CHANGELOG_DATE "${weekday}, ${CMAKE_MATCH_3} ${month} ${CMAKE_MATCH_1} 00:00:00 +0000")
configure_file(debian/changelog.in ${out}/changelog @ONLY)
add_custom_command(OUTPUT ${out}/changelog.gz
  COMMAND ${SYNERGY_GZIP} -9nc ${out}/changelog > ${out}/changelog.gz
  DEPENDS ${out}/changelog VERBATIM)
add_custom_target(synergy_changelog ALL DEPENDS ${out}/changelog.gz)
install(FILES debian/copyright ${out}/changelog.gz DESTINATION ${docdir} COMPONENT Documentation)
# docs/ as it is (user-guide.md, the other documents it links to, images/), beside the README.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${docdir} COMPONENT Documentation)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${docdir} COMPONENT Documentation
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png")

# Bash completion of the synergy CLI, generated at build time: the commands, options and what
# their values are come from the program's option tables (`synergy --bash-completion`), the
# completion function from bash-completion/synergy.
set(completion ${out}/bash-completion/synergy)
add_custom_command(OUTPUT ${completion}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/bash-completion
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:synergy> -DLOGIC=${CMAKE_CURRENT_SOURCE_DIR}/bash-completion/synergy
          -DOUT=${completion} -P ${CMAKE_CURRENT_SOURCE_DIR}/make-completion.cmake
  DEPENDS synergy bash-completion/synergy make-completion.cmake VERBATIM)
add_custom_target(synergy_completion ALL DEPENDS ${completion})
install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT Manual)
if(SYNERGY_BUILD_TESTS)
  enable_testing()  # this directory comes before the top level's enable_testing()
  add_test(NAME bash_completion
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-completion.sh $<TARGET_FILE:synergy> ${completion})
  set_tests_properties(bash_completion PROPERTIES LABELS app)
endif()

# Man pages, generated at build time by help2man from the built programs' --help and --version
# (the commands' option tables give their help), gzipped as Debian wants them: synergy(1), one synergy-COMMAND(1) per command, synergy-studio(1).
option(SYNERGY_BUILD_MANUAL "Generate the man pages with help2man" ON)
if(SYNERGY_BUILD_MANUAL)
  find_program(SYNERGY_HELP2MAN help2man)
  if(NOT SYNERGY_HELP2MAN)
    message(FATAL_ERROR "help2man not found: run scripts/install-deps, or configure with -DSYNERGY_BUILD_MANUAL=OFF")
  endif()
  set(man_pages "")
  # synergy_man_page(NAME DESCRIPTION TARGET [ARGS...]): NAME.1.gz from `TARGET ARGS --help`.
  function(synergy_man_page name description target)
    set(page ${out}/man/${name}.1)
    set(include ${CMAKE_CURRENT_SOURCE_DIR}/man/${name}.h2m)
    if(NOT EXISTS ${include})
      set(include ${CMAKE_CURRENT_SOURCE_DIR}/man/synergy-command.h2m)
    endif()
    add_custom_command(OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${SYNERGY_HELP2MAN} -DGZIP=${SYNERGY_GZIP}
              -DPROGRAM=$<TARGET_FILE:${target}> -DNAME=${name} "-DARGS=${ARGN}"
              "-DDESCRIPTION=${description}" -DVERSION=${PROJECT_VERSION}
              -DINCLUDE=${include} -DOUT=${page}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/make-man-page.cmake
      DEPENDS ${target} ${CMAKE_CURRENT_SOURCE_DIR}/make-man-page.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/help-for-man.awk ${include}
      VERBATIM)
    set(man_pages ${man_pages} ${page}.gz PARENT_SCOPE)
  endfunction()
  synergy_man_page(synergy "learn movement synergies from motion capture and animate crowds with them" synergy)
  synergy_man_page(synergy-info "report the joints, scale, feet and gait cycles of capture files" synergy info)
  synergy_man_page(synergy-learn "learn a synergy model from capture files" synergy learn)
  synergy_man_page(synergy-compare "compare the anechoic model with PCA, ICA and Fourier" synergy compare)
  synergy_man_page(synergy-export-csv "write a synergy model as CSV files" synergy export-csv)
  synergy_man_page(synergy-evaluate "measure how faithful synthesized walking is to the capture" synergy evaluate)
  synergy_man_page(synergy-simulate "run a crowd scenario and print its metrics" synergy simulate)
  synergy_man_page(synergy-synthesize "write one figure's synthesized walk as BVH" synergy synthesize)
  synergy_man_page(synergy-render "render a crowd scenario to a video file" synergy render)
  synergy_man_page(synergy-bench "measure the speed of parts of Synergy Studio" synergy bench)
  if(SYNERGY_BUILD_GUI)
    synergy_man_page(synergy-studio "animate crowds with synergies learned from motion capture (desktop application)"
                     synergy-studio)
  endif()
  add_custom_target(synergy_man_pages ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT Manual)
endif()

if(NOT SYNERGY_BUILD_GUI)
  return()
endif()

# Desktop integration: entry, metainfo, icons (the SVG, and PNGs rendered from it at build time).
install(FILES ${SYNERGY_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications COMPONENT Desktop)
# The file types it opens (shared-mime-info; its dpkg trigger updates the MIME database).
install(FILES ${SYNERGY_APP_ID}.mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME ${SYNERGY_APP_ID}.xml
        COMPONENT Desktop)
add_custom_command(OUTPUT ${out}/${SYNERGY_APP_ID}.metainfo.xml
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/${SYNERGY_APP_ID}.metainfo.xml.in
          -DOUT=${out}/${SYNERGY_APP_ID}.metainfo.xml -DVERSION=${PROJECT_VERSION}
          -DDATE=${SYNERGY_RELEASE_DATE} -DURL=${SYNERGY_PROJECT_URL}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/make-metainfo.cmake
  DEPENDS ${SYNERGY_APP_ID}.metainfo.xml.in make-metainfo.cmake VERBATIM)
add_custom_target(synergy_metainfo ALL DEPENDS ${out}/${SYNERGY_APP_ID}.metainfo.xml)
install(FILES ${out}/${SYNERGY_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo COMPONENT Desktop)

set(svg ${CMAKE_CURRENT_SOURCE_DIR}/icons/${SYNERGY_APP_ID}.svg)
install(FILES ${svg} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps COMPONENT Desktop)
find_program(SYNERGY_RSVG_CONVERT rsvg-convert)
if(NOT SYNERGY_RSVG_CONVERT)
  message(FATAL_ERROR "rsvg-convert not found (package librsvg2-bin): run scripts/install-deps")
endif()
set(pngs "")
foreach(size IN ITEMS 16 24 32 48 64 128 256 512)
  set(png ${out}/icons/${size}x${size}/${SYNERGY_APP_ID}.png)
  add_custom_command(OUTPUT ${png}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/icons/${size}x${size}
    COMMAND ${SYNERGY_RSVG_CONVERT} -w ${size} -h ${size} -o ${png} ${svg}
    DEPENDS ${svg} VERBATIM)
  list(APPEND pngs ${png})
  install(FILES ${png} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps COMPONENT Desktop)
endforeach()
add_custom_target(synergy_icons ALL DEPENDS ${pngs})
