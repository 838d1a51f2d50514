# Host-only: calibration and rendering tools use OpenCV parts that do not exist for the robot.
if(NOT NAOKIT_HOST_TOOLS)
  return()
endif()
naokit_tool(naovi naokit::core naokit::naovi naokit::naomo $<$<TARGET_EXISTS:naokit_naovi_host>:naokit_naovi_host>)
