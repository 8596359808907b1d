# cmake --install and the Debian package (CPack's DEB generator): what goes where, and the package's control
# data (docs/INSTALL.md). Included once from the top-level CMakeLists.txt after every program's folder; the
# targets are named here, not in each folder, so that moving sources between folders leaves this file alone.
#   cmake --install build --prefix /usr/local      a local install
#   (cd build && cpack -G DEB)                      build/forcelink_<version>_amd64.deb
include(GNUInstallDirs)

set(FORCELINK_PACKAGING ${PROJECT_SOURCE_DIR}/packaging)
set(FORCELINK_PROGRAMS forcelink-slave forcelink-master forcelink-view forcelink-link forcelink-analyze
    forcelink-study forcelink-falcon forcelink-daq)
install(TARGETS ${FORCELINK_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# forcelink-certs: the lab's certificates and configs in /etc/forcelink, over scripts/certs (installed beside
# it in libexec: a helper, not a command of its own).
configure_file(${FORCELINK_PACKAGING}/forcelink-certs.in ${PROJECT_BINARY_DIR}/packaging/forcelink-certs @ONLY)
install(PROGRAMS ${PROJECT_BINARY_DIR}/packaging/forcelink-certs DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/certs DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/forcelink)

# Shared files: the example configs (their relative task_file and operator_file keep working, the folder
# copied whole), the view's page and the three.js build it imports.
set(FORCELINK_DATA ${CMAKE_INSTALL_DATADIR}/forcelink)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${FORCELINK_DATA}/configs
        PATTERN udev EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/view/web/index.html ${PROJECT_SOURCE_DIR}/view/web/view.css
              ${PROJECT_SOURCE_DIR}/view/web/view.js DESTINATION ${FORCELINK_DATA}/web)
set(FORCELINK_THREE ${PROJECT_SOURCE_DIR}/view/web/node_modules/three)
install(FILES ${FORCELINK_THREE}/build/three.module.js ${FORCELINK_THREE}/build/three.core.js
        DESTINATION ${FORCELINK_DATA}/web/three)

# Documentation: the guides and the copyright.
set(FORCELINK_DOC ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${FORCELINK_DOC})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${FORCELINK_DOC} FILES_MATCHING PATTERN "*.md")
install(FILES ${FORCELINK_PACKAGING}/debian/copyright DESTINATION ${FORCELINK_DOC})

# The changelog and the man pages gzipped (-9n, as Debian's tools do: no name or time stamp) in build/packaging/gz,
# made by ALL.
set(FORCELINK_GZIPPED ${PROJECT_BINARY_DIR}/packaging/gz)
file(MAKE_DIRECTORY ${FORCELINK_GZIPPED})
configure_file(${FORCELINK_PACKAGING}/debian/changelog.in ${PROJECT_BINARY_DIR}/packaging/changelog @ONLY)
add_custom_command(OUTPUT ${FORCELINK_GZIPPED}/changelog.gz
                   COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_BINARY_DIR}/packaging/changelog ${FORCELINK_GZIPPED}/changelog
                   COMMAND gzip -9nf ${FORCELINK_GZIPPED}/changelog
                   DEPENDS ${PROJECT_BINARY_DIR}/packaging/changelog VERBATIM)
install(FILES ${FORCELINK_GZIPPED}/changelog.gz DESTINATION ${FORCELINK_DOC})

# Man pages from each program's --help (help2man), so that they never disagree with it; NAME's line below.
set(FORCELINK_ABOUT_forcelink-slave "the remote side of a bilateral teleoperation link (daemon)")
set(FORCELINK_ABOUT_forcelink-master "reads a haptic device and runs a trial against forcelink-slave")
set(FORCELINK_ABOUT_forcelink-view "a live 3-D view of a forcelink slave in the browser (daemon)")
set(FORCELINK_ABOUT_forcelink-link "a link emulator between master and slave (delay, loss, outages)")
set(FORCELINK_ABOUT_forcelink-analyze "the measures of a forcelink recording")
set(FORCELINK_ABOUT_forcelink-study "a population of scripted operators through the study's conditions")
set(FORCELINK_ABOUT_forcelink-falcon "a Novint Falcon on the bench: list, firmware, home, show, LEDs")
set(FORCELINK_ABOUT_forcelink-daq "list, watch and calibrate a DAQ board's inputs")
set(FORCELINK_ABOUT_forcelink-certs "a lab's TLS certificates and configs for forcelink in /etc/forcelink")
find_program(HELP2MAN help2man)
set(FORCELINK_MAN_PAGES "")
function(forcelink_man_page name program)
  set(page ${FORCELINK_GZIPPED}/${name}.1.gz)
  add_custom_command(
    OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${HELP2MAN} -DPROGRAM=${program} "-DABOUT=${FORCELINK_ABOUT_${name}}"
            -DVERSION=${PROJECT_VERSION} -DOUT=${page} -P ${FORCELINK_PACKAGING}/man_page.cmake
    DEPENDS ${ARGN} ${FORCELINK_PACKAGING}/man_page.cmake VERBATIM)
  set(FORCELINK_MAN_PAGES ${FORCELINK_MAN_PAGES} ${page} PARENT_SCOPE)
endfunction()
if(HELP2MAN)
  foreach(program ${FORCELINK_PROGRAMS})
    forcelink_man_page(${program} $<TARGET_FILE:${program}> ${program})
  endforeach()
  forcelink_man_page(forcelink-certs ${PROJECT_BINARY_DIR}/packaging/forcelink-certs
                     ${FORCELINK_PACKAGING}/forcelink-certs.in)
  install(FILES ${FORCELINK_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: no man pages (scripts/lib/setup.sh installs it)")
endif()
add_custom_target(forcelink_packaging_files ALL DEPENDS ${FORCELINK_GZIPPED}/changelog.gz ${FORCELINK_MAN_PAGES})

# System integration: the Falcon's udev rule, the units, the lab's own configs (conffiles).
set(FORCELINK_UDEV_RULES_DIR /usr/lib/udev/rules.d CACHE PATH "where the udev rule is installed")
set(FORCELINK_SYSTEMD_UNIT_DIR /usr/lib/systemd/system CACHE PATH "where the systemd units are installed")
install(FILES ${PROJECT_SOURCE_DIR}/configs/udev/99-forcelink-falcon.rules DESTINATION ${FORCELINK_UDEV_RULES_DIR})
install(FILES ${FORCELINK_PACKAGING}/systemd/forcelink-slave@.service ${FORCELINK_PACKAGING}/systemd/forcelink-view@.service
        DESTINATION ${FORCELINK_SYSTEMD_UNIT_DIR})
set(FORCELINK_CONFFILES loopback.yaml loopback-view.env)
foreach(file ${FORCELINK_CONFFILES})
  install(FILES ${FORCELINK_PACKAGING}/etc/${file} DESTINATION /etc/forcelink)
  string(APPEND FORCELINK_CONFFILES_TEXT "/etc/forcelink/${file}\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/packaging/conffiles "${FORCELINK_CONFFILES_TEXT}")

# The Debian package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME forcelink)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "forcelink maintainers <forcelink@example.org>")
# DESTDIR staging, so that the absolute destinations (/etc/forcelink, the units, the udev rule) land in the
# package and not on the machine that builds it.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
    WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # forcelink_<version>_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the libraries' packages from dpkg-shlibdeps, not by hand
# adduser: postinst's system user; openssl: forcelink-certs. Added to what dpkg-shlibdeps finds.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, openssl")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd, udev")
# CPack indents each line after the first and turns the empty one into " ." (Debian's paragraph break).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "bilateral haptic teleoperation over TCP
forcelink-master reads a haptic device (a Novint Falcon, an arm on a DAQ
board, or a scripted operator) and sends force demands to forcelink-slave,
which integrates the remote side's dynamics or drives a real arm and returns
the environment forces, in real time at 1 kHz or in lockstep, over a
versioned protocol with TLS 1.3.

The package has the programs, systemd units for the slave and the view,
the Falcon's udev rule, example configs, man pages, and forcelink-certs for
a lab's certificates.")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${FORCELINK_PACKAGING}/debian/postinst ${FORCELINK_PACKAGING}/debian/prerm
    ${FORCELINK_PACKAGING}/debian/postrm ${PROJECT_BINARY_DIR}/packaging/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
