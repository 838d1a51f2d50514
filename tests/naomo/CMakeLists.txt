# Each subfolder with a CMakeLists.txt is one area's tests or benchmarks.
naokit_add_subdirs()
