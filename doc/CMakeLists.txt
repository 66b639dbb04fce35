# The API reference: `cmake --build build --target doc` writes build/doc/html/index.html.
# Only where Doxygen is installed (apt-get install doxygen); the build itself never needs it.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no 'doc' target (apt-get install doxygen to get one)")
  return()
endif()

set(DOXYGEN_PROJECT_NAME "ld")
set(DOXYGEN_PROJECT_NUMBER ${PROJECT_VERSION})
set(DOXYGEN_PROJECT_BRIEF "Automatic lens distortion correction with one-parameter division models (OpenCV module cv::ld)")
set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(DOXYGEN_GENERATE_HTML YES)
set(DOXYGEN_GENERATE_LATEX NO)
set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/README.md)
set(DOXYGEN_IMAGE_PATH ${PROJECT_SOURCE_DIR}/doc/images ${PROJECT_SOURCE_DIR})
set(DOXYGEN_EXCLUDE_PATTERNS "*/src/*" "*/test/*" "*/perf/*")
# The formulas of the headers (\f$ ... \f$) without a LaTeX installation: MathJax renders them in
# the browser.
set(DOXYGEN_USE_MATHJAX YES)
set(DOXYGEN_EXTRACT_ALL NO)
set(DOXYGEN_EXTRACT_STATIC YES)
set(DOXYGEN_SORT_MEMBER_DOCS NO)
set(DOXYGEN_QUIET YES)
set(DOXYGEN_WARN_LOGFILE ${CMAKE_CURRENT_BINARY_DIR}/doxygen-warnings.log)
# OpenCV's export and bindings annotations mean nothing to a reader: expand them away, as
# OpenCV's own documentation build does.
set(DOXYGEN_ENABLE_PREPROCESSING YES)
set(DOXYGEN_MACRO_EXPANSION YES)
set(DOXYGEN_EXPAND_ONLY_PREDEF YES)
set(DOXYGEN_PREDEFINED
  "CV_EXPORTS=" "CV_EXPORTS_W=" "CV_EXPORTS_W_SIMPLE=" "CV_EXPORTS_W_MAP=" "CV_WRAP=" "CV_PROP=" "CV_PROP_RW="
  "CV_OUT=" "CV_IN_OUT=" "CV_WRAP_AS(x)=" "CV_WRAP_DEFAULT(x)=" "CV_DEPRECATED=" "CV_NODISCARD=")
set(DOXYGEN_MARKDOWN_SUPPORT YES)
set(DOXYGEN_AUTOLINK_SUPPORT YES)

set(LD_DOC_INPUTS ${PROJECT_SOURCE_DIR}/modules/ld/include)
foreach(page README.md doc/tutorial.md doc/parameters.md doc/capi.md doc/performance.md CHANGELOG.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${page})
    list(APPEND LD_DOC_INPUTS ${PROJECT_SOURCE_DIR}/${page})
  endif()
endforeach()
doxygen_add_docs(doc ${LD_DOC_INPUTS}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "API reference (Doxygen) into ${CMAKE_CURRENT_BINARY_DIR}/html")
