p3dx_add_test(localization_motion_model_test SOURCES motion_model_test.cpp
              LIBS p3dx::localization)
p3dx_add_test(localization_likelihood_field_test SOURCES likelihood_field_test.cpp
              LIBS p3dx::localization)
p3dx_add_test(localization_health_test SOURCES health_test.cpp LIBS p3dx::localization)
p3dx_add_test(localization_background_job_test SOURCES background_job_test.cpp
              LIBS p3dx::localization)
p3dx_add_test(localization_resampling_test SOURCES resampling_test.cpp LIBS p3dx::localization)
p3dx_add_test(localization_particle_filter_test SOURCES particle_filter_test.cpp
              LIBS p3dx::localization p3dx_test_support)
p3dx_add_test(localization_runner_test SOURCES localization_runner_test.cpp
              LIBS p3dx::localization p3dx_test_support)
p3dx_add_test(localization_fifth_floor_lap_test SOURCES fifth_floor_lap_test.cpp
              LIBS p3dx::localization p3dx::sim p3dx::mission p3dx_test_support)
