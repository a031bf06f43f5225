# pgt tune: a seeded search (pagmo2: CMA-ES, NSGA-II) over the tracker's parameters, each trial the
# scenarios x seeds as a sweep of child runs; trials.csv, best.yaml, pareto.csv, report.html.
# pagmo (and Boost.Serialization, TBB behind it) is included by search.cpp alone.
find_package(Pagmo REQUIRED)
add_library(eval_tune STATIC
  search.cpp
  space.cpp
  tune.cpp
  tune_report.cpp
)
target_include_directories(eval_tune PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_tune PUBLIC eval_sweep eval_compare eval_stats eval_io
                      PRIVATE eval_metrics_reader Pagmo::pagmo yaml-cpp nlohmann_json::nlohmann_json)
pgt_set_compiler_options(eval_tune)
