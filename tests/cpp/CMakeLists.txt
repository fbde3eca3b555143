find_package(doctest REQUIRED)

foreach(name checks parameters model eigenvalues stability batch critical_speed delay contact nonlinear)
  add_executable(test_${name} test_main.cpp test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE bogie_core doctest::doctest)
  target_compile_options(test_${name} PRIVATE -Wall -Wextra)
  add_test(NAME ${name} COMMAND test_${name})
endforeach()
