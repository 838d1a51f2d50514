naokit_add_gtest(naovi_scan_test
  SOURCES camera_model_test.cpp field_boundary_test.cpp scanlines_test.cpp scanlines_fast_test.cpp
  scan_grid_test.cpp
  LIBS naokit::naovi)
# A separate program: it replaces the global operator new to count allocations in the hot path.
naokit_add_gtest(naovi_scan_alloc_test
  SOURCES alloc_test.cpp
  LIBS naokit::naovi)
