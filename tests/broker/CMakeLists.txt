# Broker tests: configuration parser, ordering, loader, lifecycle, method calls, threads, watchdog,
# signals, control socket. The small module libraries below are loaded by the tests with dlopen.
foreach(m test_module no_entry bad_abi)
  add_library(broker_${m} MODULE modules/${m}.cpp)
  target_link_libraries(broker_${m} PRIVATE naokit::core)
  set_target_properties(broker_${m} PROPERTIES CXX_VISIBILITY_PRESET hidden)
  naokit_target(broker_${m})
endforeach()

naokit_add_gtest(broker_tests SOURCES config_test.cpp order_test.cpp broker_test.cpp control_test.cpp
  LIBS naokit::core TIMEOUT 120)
target_compile_definitions(broker_tests PRIVATE
  BROKER_TEST_MODULE="$<TARGET_FILE:broker_test_module>"
  BROKER_NO_ENTRY_MODULE="$<TARGET_FILE:broker_no_entry>"
  BROKER_BAD_ABI_MODULE="$<TARGET_FILE:broker_bad_abi>"
  BROKER_HELLO_MODULE="$<TARGET_FILE:hello_module>")
add_dependencies(broker_tests broker_test_module broker_no_entry broker_bad_abi hello_module)
