find_package(doctest REQUIRED)

# doctest's main (the framework's implementation) is compiled once and linked into every test.
add_library(test_main OBJECT test_main.cpp)
target_link_libraries(test_main PRIVATE doctest::doctest)

foreach(name checks parameters model eigenvalues stability batch critical_speed delay sensitivity sqp contact nonlinear)
  add_executable(test_${name} $<TARGET_OBJECTS:test_main> test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE bogie_core doctest::doctest)
  target_compile_options(test_${name} PRIVATE -Wall -Wextra)
  # Eigen and doctest parsed once for all the tests (the first test's header, reused).
  if(name STREQUAL "checks")
    target_precompile_headers(test_checks PRIVATE <doctest/doctest.h> <Eigen/Dense> <complex> <vector>)
  else()
    target_precompile_headers(test_${name} REUSE_FROM test_checks)
  endif()
  add_test(NAME ${name} COMMAND test_${name})
endforeach()
