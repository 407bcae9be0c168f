# exabot_report: the run reports of exabot_experiment and exabot_replay_eval (--report DIR) as one
# self-contained HTML page, and the SVG plots (also exabot_experiment's plot.svg). No DDS.
exabot_add_library(exabot_report
  SOURCES src/svg_plot.cpp src/html_report.cpp
  PUBLIC_LIBS opencv_core
  PRIVATE_LIBS exabot_atomic_file opencv_imgproc opencv_imgcodecs)
