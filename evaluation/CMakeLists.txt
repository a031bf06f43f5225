# The bench's driver, in rooms. Each folder is one STATIC target; dependencies point one way:
#   cli -> sweep, run -> report -> metrics -> pipeline -> (sim, render, tracker_*), and io below them all;
#   cli -> compare -> io (compare reads outputs from disk, never the pipeline).
# The pgt executable is cli/main.cpp alone.
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

foreach(room IN ITEMS io pipeline metrics report run sweep compare cli)
  add_subdirectory(${room})
endforeach()
