flightid_add_library(pipeline
  SOURCES batch_pipeline.cc check_pipeline.cc design_pipeline.cc fit_folder.cc fit_pipeline.cc fitted_model.cc init_pipeline.cc predict_pipeline.cc reconstruct_pipeline.cc report_pipeline.cc validate_pipeline.cc
  # frequency-domain analyses
  frequency_response_pipeline.cc frequency_response_text.cc equivalent_system_fit.cc
  recursive_fit_pipeline.cc
  DEPS flightid::core flightid::models flightid::inputs flightid::simulate flightid::trim
       flightid::modes flightid::frequency flightid::identify flightid::validate flightid::report
  PRIVATE_DEPS flightid::io yaml-cpp)
