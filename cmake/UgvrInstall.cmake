# ugvr as a library: libugvr.so beside libugvr.a, what `cmake --install` installs, the CMake package
# (find_package(ugvr) -> ugvr::ugvr, ugvr::ugvr_static) and the Debian package (cpack -G DEB).
# Included by the top-level CMakeLists after src/ and apps/, so that every source of ugvr_core is known.
include(CMakePackageConfigHelpers)

# The shared library: libugvr.a's sources compiled once more, position-independent (ugvr_pic), with the same
# definitions, include folders, options and dependencies. -fno-semantic-interposition lets GCC inline and
# call directly the library's own functions, which -fPIC alone would route through the PLT.
get_target_property(UGVR_LIBRARY_SOURCES ugvr_core SOURCES)
add_library(ugvr_pic OBJECT ${UGVR_LIBRARY_SOURCES})
set_target_properties(ugvr_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(ugvr_pic PRIVATE $<TARGET_PROPERTY:ugvr_core,COMPILE_DEFINITIONS>)
target_include_directories(ugvr_pic PRIVATE $<TARGET_PROPERTY:ugvr_core,INCLUDE_DIRECTORIES>)
target_compile_options(ugvr_pic PRIVATE $<TARGET_PROPERTY:ugvr_core,COMPILE_OPTIONS>)
# ugvr_core's dependencies (the top-level CMakeLists and src/distributed).
set(UGVR_LIBRARY_DEPENDENCIES Threads::Threads nlohmann_json::nlohmann_json ZLIB::ZLIB PNG::PNG JPEG::JPEG Freetype::Freetype
    pugixml::pugixml PkgConfig::CERF PkgConfig::LIBDEFLATE PkgConfig::LZ4 PkgConfig::LZMA CGNS::CGNS ${UGVR_EXODUSII_LIBRARY} ${CMAKE_DL_LIBS})
if(UGVR_HAVE_MPI)
  list(APPEND UGVR_LIBRARY_DEPENDENCIES MPI::MPI_CXX)
endif()
target_link_libraries(ugvr_pic PRIVATE ${UGVR_LIBRARY_DEPENDENCIES})
check_cxx_compiler_flag(-fno-semantic-interposition UGVR_HAVE_NO_SEMANTIC_INTERPOSITION)
if(UGVR_HAVE_NO_SEMANTIC_INTERPOSITION)
  target_compile_options(ugvr_pic PRIVATE -fno-semantic-interposition)
endif()
add_library(ugvr_shared SHARED)
add_library(ugvr::ugvr ALIAS ugvr_shared)
# No ABI promise between 0.x versions: the soname names major.minor (libugvr.so.0.1).
set_target_properties(ugvr_shared PROPERTIES
  OUTPUT_NAME ugvr EXPORT_NAME ugvr
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_link_libraries(ugvr_shared PRIVATE ugvr_pic ${UGVR_LIBRARY_DEPENDENCIES})
# The sanitizer and fuzzing builds test the static library only.
if(UGVR_SANITIZE OR UGVR_FUZZ)
  set_target_properties(ugvr_pic ugvr_shared PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
# What a program using libugvr.so needs: the headers, threads, and the MPI flag the headers are built with.
# (ZLIB, PNG, JPEG, FreeType, pugixml, libcerf, LZ4, LZMA, CGNS and MPI stay private: libugvr.so's own
# dependencies. FFmpeg's libraries are the video module's, libugvr_video.so, which libugvr loads with dlopen.)
target_include_directories(ugvr_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ugvr_shared PUBLIC cxx_std_20)
target_link_libraries(ugvr_shared PUBLIC Threads::Threads)
if(UGVR_HAVE_MPI)
  target_compile_definitions(ugvr_shared PUBLIC UGVR_HAVE_MPI=1)
endif()
# The library's calls bind to its own functions: a program's copy of an inline function from the headers,
# compiled with other flags, cannot replace the one inside libugvr.so (and the calls skip the PLT).
target_link_options(ugvr_shared PRIVATE LINKER:-Bsymbolic-functions)
# Every symbol resolved at link time: a dependency missing from libugvr.so fails here, not in a user's program.
# (Not with sanitizers: their runtime is linked into the executable only.)
if(NOT UGVR_SANITIZE AND NOT UGVR_FUZZ)
  target_link_options(ugvr_shared PRIVATE LINKER:--no-undefined)
endif()

# Installed: the two libraries, the public headers, the ugvr executable and the package files. The tests,
# benchmarks and fuzzers have no install rules.
install(TARGETS ugvr_shared ugvr_core EXPORT ugvrTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ugvr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The video encoder module, where src/output/video_module.cpp looks from bin/ugvr and from libugvr.so.
install(TARGETS ugvr_video LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/ugvr)
set(ugvr_header_excludes)
if(NOT UGVR_HAVE_MPI)
  set(ugvr_header_excludes PATTERN distributed.h EXCLUDE)  # declares what only an MPI build defines
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ugvr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" ${ugvr_header_excludes})

set(ugvr_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ugvr)
install(EXPORT ugvrTargets NAMESPACE ugvr:: DESTINATION ${ugvr_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ugvrConfig.cmake.in ${PROJECT_BINARY_DIR}/ugvrConfig.cmake
                              INSTALL_DESTINATION ${ugvr_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ugvrConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ugvrConfig.cmake ${PROJECT_BINARY_DIR}/ugvrConfigVersion.cmake ${PROJECT_SOURCE_DIR}/cmake/FindCGNS.cmake
        DESTINATION ${ugvr_cmake_dir})

# The Debian package: `cpack -G DEB` (or `cmake --build build --target package`) in the build folder gives
# ugvr_<version>_<arch>.deb with everything above under /usr. Its dependencies are the shared libraries
# ugvr, libugvr.so and the video module link, found by dpkg-shlibdeps (dpkg-dev; libfreetype6 among them), and the font the
# legend and labels are drawn with, which ugvr opens at run time (src/output/font_file.cpp).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
if(UGVR_HAVE_PYTHON)  # the Python module (python/) needs numpy; the command and the library do not
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-numpy")
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ugvr)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
if(NOT CPACK_PACKAGE_CONTACT)  # -DCPACK_PACKAGE_CONTACT="Name <mail>" for another maintainer
  set(CPACK_PACKAGE_CONTACT "Ugvr maintainers <maintainers@users.noreply.ugvr.example>")
endif()
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "direct volume renderer for unstructured grids")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"Renders tetrahedral and mixed-cell meshes (VTK .vtu and legacy .vtk) by
multi-threaded cell projection with the exact integral of linear transfer
functions, to PNG or JPEG images and MP4 or WebM videos. Contains the ugvr command, the library (libugvr.so,
libugvr.a), its headers and its CMake package (find_package(ugvr)).")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)  # a shlibs file for libugvr.so, and ldconfig on install
# Building a program against the installed package needs what ugvr itself is built with (ugvrConfig.cmake finds them).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake, g++, pkg-config, zlib1g-dev, libpng-dev, libjpeg62-turbo-dev, libfreetype-dev, libpugixml-dev, libcerf-dev, liblz4-dev, liblzma-dev, libcgns-dev, libexodusii-dev")
if(UGVR_HAVE_MPI)
  string(APPEND CPACK_DEBIAN_PACKAGE_SUGGESTS ", libopenmpi-dev, openmpi-bin")
endif()
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
