# Third-party dependencies. The robot side (core, naovi, naomo) may use only what co-installs for
# i386 on Debian 12: Eigen (headers), urdfdom, OpenCV core+imgproc, libjpeg, libpng, GoogleTest.
# See docs/building.md for the reasons.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(PkgConfig)

# Debian ships OpenCV's CMake config only in libopencv-dev, which pulls in ~670 MB and does not
# co-install for i386; find the component libraries directly instead.
include(NaokitFindOpenCV)
naokit_find_opencv(core imgproc)
if(NAOKIT_HOST_TOOLS)
  naokit_find_opencv(imgcodecs calib3d features2d flann)
endif()

find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)

if(NAOKIT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(NAOKIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# urdfdom's exported targets differ between versions; wrap them in one name.
if(NOT TARGET naokit_urdfdom)
  add_library(naokit_urdfdom INTERFACE)
  target_include_directories(naokit_urdfdom INTERFACE ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(naokit_urdfdom INTERFACE ${urdfdom_LIBRARIES})
endif()
