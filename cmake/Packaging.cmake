# What `cmake --install` installs and what `cpack -G DEB` packs: the three programs, the shipped
# cases and reference data, the docs, the systemd system unit and sphd's config file.
#   cmake --install build --prefix ~/.local          # a user's own install
#   (cd build && cpack -G DEB)                       # sph_VERSION_ARCH.deb, installs into /usr
include(GNUInstallDirs)

# sphd runs each job in sph-worker, which it looks for beside itself.
install(TARGETS sphd sph-worker sphctl sph-run sph-ftle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sph/cases)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/reference/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sph/reference)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/protocol/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME protocol.md)
if(EXISTS ${PROJECT_SOURCE_DIR}/docs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
install(FILES ${PROJECT_SOURCE_DIR}/deploy/sphd.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/user/sphd.service
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sph/systemd-user)
# sphd's config file with every option at its default; the package's postinst copies it to
# /etc/sph/sphd.conf (which the system unit reads) unless that exists.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/sphd.conf DESTINATION ${CMAKE_INSTALL_DATADIR}/sph)

set(CPACK_PACKAGE_NAME sph)
set(CPACK_PACKAGE_VENDOR "The sph project")
set(CPACK_PACKAGE_CONTACT "The sph project <sph@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "delta+-SPH simulation service: sphd, sphctl and sph-run")
set(CPACK_PACKAGE_DESCRIPTION
    "A daemon (sphd) owning a durable queue of delta+-SPH runs, served as JSON-RPC over TCP; a "
    "client (sphctl) for submission, live monitoring and validation suites; sph-run for one case.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/deploy/debian/postinst ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
    ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
