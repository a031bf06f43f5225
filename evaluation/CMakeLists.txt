# The bench's driver, in rooms. Each folder is one STATIC target; dependencies point one way:
#   cli -> tune -> sweep, compare; cli -> suite, sweep, run -> report -> metrics -> pipeline -> scenario -> (sim, render, tracker_*);
#   run, sweep, tune, cli -> sensor_cache -> pipeline;
#   cli -> compare -> stats, io (compare reads outputs from disk, never the pipeline); suite -> stats;
#   io and stats below them all.
# The pgt executable is cli/pgt.cpp alone, calling cli/main.cpp's dispatcher.
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

foreach(room IN ITEMS io stats scenario pipeline sensor_cache metrics report run suite sweep compare tune cli)
  add_subdirectory(${room})
endforeach()
