# Pipeline tests that need the pipeline library (the output directory of a plan).
reconplan_add_test(NAME pipeline SOURCES output_directory_test.cpp LIBS reconplan_pipeline)
