# Repository hygiene and the contrib build's apt sources, without network:
# - hygiene_no_urls: no URL or package-host name in the tracked files (test/check_no_urls.py;
#   allowed: the licence's address in LICENSE and the paper's DOI); hygiene_no_urls_self_test
#   shows that the check finds them.
# - contrib_apt_sources_<case>: the deb-src lines scripts/build_opencv_contrib.sh --print-deb-src
#   derives from fake apt etc dirs (one-line, deb822, both, none, none for the suite in use).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found: the repository hygiene tests are not registered")
  return()
endif()

add_test(NAME hygiene_no_urls COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/check_no_urls.py ${PROJECT_SOURCE_DIR})
add_test(NAME hygiene_no_urls_self_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/check_no_urls.py --self-test)
set_tests_properties(hygiene_no_urls hygiene_no_urls_self_test PROPERTIES LABELS hygiene TIMEOUT 60)

# - hygiene_opencv_test_style: the module's test files as opencv_test_ld and opencv_perf_ld need
#   them (test/check_opencv_test_style.py), which only the contrib build compiles.
add_test(NAME hygiene_opencv_test_style
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/check_opencv_test_style.py ${PROJECT_SOURCE_DIR}/modules/ld)
set_tests_properties(hygiene_opencv_test_style PROPERTIES LABELS hygiene TIMEOUT 60)

foreach(case one_line deb822 mixed empty no_match)
  add_test(NAME contrib_apt_sources_${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/check_contrib_apt_sources.py
            ${PROJECT_SOURCE_DIR}/scripts/build_opencv_contrib.sh ${case})
  set_tests_properties(contrib_apt_sources_${case} PROPERTIES LABELS hygiene TIMEOUT 60)
endforeach()
