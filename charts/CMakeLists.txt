# rope::charts: the paper's figures as PNG charts, drawn by PLplot's cairo PNG device. Depends on
# no other rope module (the binaries that chart benchmark data write through rope::sim's
# atomic files).
rope_add_library(charts
  SOURCES
    src/chart.cc
    src/chart_draw.cc
    src/plplot_page.cc
    src/series_statistics.cc
  PRIVATE_DEPS PkgConfig::PLPLOT)

if(ROPE_BUILD_TESTS)
  add_subdirectory(test)
endif()
