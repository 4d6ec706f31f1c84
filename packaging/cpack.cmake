# The Debian package (cpack -G DEB, run by scripts/package): one synergy-studio .deb holding every
# install component, its library dependencies computed from the binaries by dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME synergy-studio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The Synergy Studio developers")
set(CPACK_PACKAGE_CONTACT "Synergy Studio developers <dev@synergy-studio.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "animate walking crowds with synergies learned from motion capture")
set(CPACK_PACKAGE_INSTALL_DIRECTORY synergy-studio)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_THREADS 2)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(CPACK_DEBIAN_PACKAGE_NAME synergy-studio)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The one runtime dependency the binaries do not show: Qt's X11 platform plugin, loaded at run time.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
# `synergy render` on a machine without a display runs under xvfb-run.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, xauth")
# The control file's extended description (its synopsis is CPACK_PACKAGE_DESCRIPTION_SUMMARY).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"Synergy Studio learns movement synergies from motion capture: a few source
signals, shifted by joint-specific delays and mixed with style-specific
weights, that reproduce full-body walking in many styles. Van der Pol
oscillators drive the sources in real time, and couplings between them make
a crowd walk in step, follow a leader, avoid each other and change emotion.
.
This package contains the desktop application synergy-studio (3D crowd view,
live parameters, plots of the learned synergies, video export) and the
synergy command line (BVH and ASF/AMC import, learning, simulation, BVH, CSV
and MP4 export, benchmarks), with the bundled default model and scenarios.")

include(CPack)
