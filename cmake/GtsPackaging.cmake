# Installing and packaging: the two programs, the GUI's desktop integration (menu entry, icon,
# MIME type of *.gtsproj, AppStream metainfo), man pages made from the programs' --help, and
# CPack's Debian package (packaging/build-deb.sh). Its runtime dependencies come from
# dpkg-shlibdeps, i.e. from the libraries the programs really link.
include(GNUInstallDirs)
set(GTS_APP_ID org.gtstudio.GTStudio)
set(gts_linux ${PROJECT_SOURCE_DIR}/packaging/linux)

if(GTS_BUILD_GUI)
  install(FILES ${gts_linux}/${GTS_APP_ID}.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${gts_linux}/${GTS_APP_ID}.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES ${gts_linux}/${GTS_APP_ID}.mime.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME ${GTS_APP_ID}.xml)
  configure_file(${gts_linux}/${GTS_APP_ID}.metainfo.xml
                 ${PROJECT_BINARY_DIR}/${GTS_APP_ID}.metainfo.xml @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${GTS_APP_ID}.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
endif()

# The Slurm job scripts (packaging/slurm), for clusters the package is installed on.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/packaging/slurm/submit.sh
                 ${PROJECT_SOURCE_DIR}/packaging/slurm/synth.sbatch
                 ${PROJECT_SOURCE_DIR}/packaging/slurm/visibility.sbatch
                 ${PROJECT_SOURCE_DIR}/packaging/slurm/detect.sbatch
                 ${PROJECT_SOURCE_DIR}/packaging/slurm/export.sbatch
                 ${PROJECT_SOURCE_DIR}/packaging/slurm/merge.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/gtstudio/slurm)

# Man pages, remade whenever a program is (help2man, from Debian's help2man); for the package,
# which needs the GUI, so not in the sanitizer builds without it.
find_program(HELP2MAN_PROGRAM help2man)
if(HELP2MAN_PROGRAM AND GTS_BUILD_GUI)
  set(gts_man_dir ${PROJECT_BINARY_DIR}/man)
  set(gts_man_pages ${gts_man_dir}/gtstudio-cli.1.gz ${gts_man_dir}/gtstudio.1.gz)
  set(gts_man_programs gtstudio-cli gtstudio)
  add_custom_command(
    OUTPUT ${gts_man_pages}
    COMMAND bash ${PROJECT_SOURCE_DIR}/packaging/make-man.sh $<TARGET_FILE_DIR:gtstudio-cli>
            ${gts_man_dir}
    DEPENDS ${gts_man_programs} ${PROJECT_SOURCE_DIR}/packaging/make-man.sh
    COMMENT "Man pages from the programs' --help")
  add_custom_target(gts_man_pages ALL DEPENDS ${gts_man_pages})
  install(FILES ${gts_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
elseif(NOT HELP2MAN_PROGRAM)
  message(STATUS "help2man not found: no man pages (packaging/install-deps.sh installs it)")
endif()

# Packaging installs what packaging/build-deb.sh built, not every test and benchmark.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gtstudio)
set(CPACK_PACKAGE_VENDOR "GT Studio")
set(CPACK_PACKAGE_CONTACT "GT Studio developers <gtstudio@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "inspect detections and correct the ground truth of RGB-D datasets")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "GT Studio opens tabletop RGB-D object-instance datasets (Willow and Challenge, BOP, folders "
    "of PCD clouds), runs an instance detector in the background, overlays its hypotheses and the "
    "posed object meshes on the cloud and the image, and lets its users correct the ground truth "
    "- above all per-object visibility labels - and export corrected datasets (Willow, "
    "Willow-Vis, Willow-20, BOP). gtstudio-cli runs the same work in batch jobs, sharded over "
    "machines.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Not libraries the programs link, but what they need at run time: a font for Qt's text and
# Mesa's software OpenGL where no GPU driver is installed (VTK renders through OpenGL).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "parallel, slurm-client")
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/deb)
include(CPack)
