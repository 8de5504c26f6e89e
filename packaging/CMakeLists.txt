# Installing and packaging: `vvrt` in <prefix>/bin, the bundled assets in <prefix>/share/vvrt
# (where the binary looks for them, app/commands/asset_dir.cpp), a desktop entry and its icon,
# and a man page made from --help. scripts/package.sh builds the .deb with CPack.
include(GNUInstallDirs)

install(TARGETS vvrt RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/assets/" DESTINATION "${CMAKE_INSTALL_DATADIR}/vvrt")
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/vvrt.desktop" DESTINATION "${CMAKE_INSTALL_DATADIR}/applications")
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/vvrt.svg" DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${CMAKE_CURRENT_SOURCE_DIR}/copyright"
        DESTINATION "${CMAKE_INSTALL_DOCDIR}")

# The man page needs help2man (Debian: help2man); without it the build goes on without one and
# scripts/package.sh refuses to package.
find_program(HELP2MAN_PROGRAM help2man)
if(HELP2MAN_PROGRAM)
  set(VVRT_MAN_PAGE "${CMAKE_CURRENT_BINARY_DIR}/vvrt.1.gz")
  add_custom_command(
    OUTPUT "${VVRT_MAN_PAGE}"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/man_page.sh" "$<TARGET_FILE:vvrt>" "${VVRT_MAN_PAGE}"
    DEPENDS vvrt "${CMAKE_CURRENT_SOURCE_DIR}/man_page.sh"
    COMMENT "Writing the man page from vvrt --help")
  add_custom_target(vvrt_man ALL DEPENDS "${VVRT_MAN_PAGE}")
  install(FILES "${VVRT_MAN_PAGE}" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
else()
  message(STATUS "help2man not found: no man page (sudo apt-get install help2man)")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME vvrt)
set(CPACK_PACKAGE_VENDOR "VVRT")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "volume raycasting teaching tool")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "VVRT shows how volume raycasting turns a voxel grid (CT, MRI, microscopy) into an image:\n"
    " a CPU reference tracer, a live GLSL raycaster in a desktop window with teaching panels,\n"
    " and a headset mode through OpenXR. It reads raw, NRRD and NIfTI volumes and comes with\n"
    " an MNI152 brain to start from.")
set(CPACK_PACKAGE_CONTACT "VVRT maintainers <vvrt@localhost>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "VVRT maintainers <vvrt@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # vvrt_<version>_<arch>.deb
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
# The linked libraries' packages (dpkg-shlibdeps), and libGL, which GLFW opens at run time.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgl1")
set(CPACK_OUTPUT_FILE_PREFIX "${PROJECT_BINARY_DIR}/package")
include(CPack)
