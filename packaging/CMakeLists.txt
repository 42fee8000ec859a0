# Installation of the presets and the desktop integration (app/CMakeLists.txt installs the two
# programs), and the Debian package and tarball that `cpack` builds from it:
#   cmake --build build && (cd build && cpack)    # hbac-workbench_<version>_<arch>.deb and
#                                                 # hbac-workbench-<version>-Linux.tar.gz
# cpack packages what is built: CMAKE_SKIP_INSTALL_ALL_DEPENDENCY (top CMakeLists.txt) keeps it
# from building the whole project first.
# Every path is relative to the prefix (/usr in the .deb), so the tarball unpacks anywhere and
# both programs find their presets at <bindir>/../share/hbac-workbench/presets.

set(HBAC_APP_ID org.hbacworkbench.HbacWorkbench)
set(HBAC_RESOURCES ${PROJECT_SOURCE_DIR}/resources)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/presets/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hbac-workbench/presets)
# The sharded-sweep scripts (README, "Sweeps on a cluster"); installed, they take hbac-cli from PATH.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/packaging/slurm-sweep.sh ${PROJECT_SOURCE_DIR}/packaging/parallel-sweep.sh
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hbac-workbench)
install(FILES ${HBAC_RESOURCES}/${HBAC_APP_ID}.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${HBAC_RESOURCES}/${HBAC_APP_ID}.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${HBAC_RESOURCES}/${HBAC_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)

set(HBAC_PACKAGE_CONTACT "HBAC Workbench maintainers <maintainers@hbacworkbench.org>"
    CACHE STRING "Maintainer of the Debian package (name <email>)")

set(CPACK_GENERATOR DEB TGZ)
set(CPACK_PACKAGE_NAME hbac-workbench)
set(CPACK_PACKAGE_VENDOR "HBAC Workbench")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${HBAC_PACKAGE_CONTACT})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "workbench for hierarchical backpropagated adaptive critics")
set(CPACK_PACKAGE_DESCRIPTION
    "HBAC Workbench implements J. W. Jameson's \"Reinforcement Control with
Hierarchical Backpropagated Adaptive Critics\" (1990): the cart-pole plant of
the paper, the Indirect and Direct Backpropagated Adaptive Critics, the
two-level critic with its phases I-IV and Response Induction learning.
It provides hbac, a desktop workbench that trains while it animates the
cart-pole and plots the learning, and hbac-cli, a command line for headless
experiments, sweeps and the reproduction of the paper's tables. Presets for
every experiment of the paper are included.")
set(CPACK_STRIP_FILES ON)
set(CPACK_VERBATIM_VARIABLES ON)

# Debian package. The dependencies are the packages that provide the libraries both programs link
# (readelf -d NEEDED, dpkg -S; minimum versions as dpkg-shlibdeps derives them on Debian 12),
# plus the Qt platform plugins the window needs at run time (only recommended by libqt6gui6).
# packaging/check-package.sh fails when a linked library's package is missing from this list.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.34), libgcc-s1 (>= 3.0), libstdc++6 (>= 11), libqt6core6 (>= 6.4.0), \
libqt6gui6 (>= 6.1.2), libqt6widgets6 (>= 6.3.0), libqt6svg6 (>= 6.2.0), \
libqcustomplot2.1-qt6 (>= 2.1.0+dfsg1), qt6-qpa-plugins")

# Source tarball (cpack --config CPackSourceConfig.cmake): the checkout without builds or Git.
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/\\.git/" "/build[^/]*/")

include(CPack)

# Builds both packages into a folder of its own, checks their contents and runs the programs from
# them. Not in sanitizer builds (.ci/run): nobody packages those, and their programs link the
# sanitizer runtimes, which the .deb rightly does not depend on.
if(BUILD_TESTING AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME tst_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-package.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/tst_package)
  set_tests_properties(tst_package PROPERTIES TIMEOUT 1800)
endif()
