p3dx_add_library(localization
  SOURCES likelihood_field.cpp motion_model.cpp resampling.cpp particle_filter.cpp
          particle_filter_search.cpp
          odometry_only.cpp localization_runner.cpp health.cpp background_job.cpp
  PUBLIC_DEPS p3dx::map p3dx::robot p3dx::geometry Eigen3::Eigen Threads::Threads)
