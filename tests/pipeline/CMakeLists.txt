# Runs the default pipeline in-process (a whole evolution): left out of the sanitizer passes.
finforge_test(pipeline_tests SOURCES pipeline_resume_test.cpp pipeline_graded_test.cpp pipeline_voxel_test.cpp LIBS finforge_pipeline LABELS "external")
# The pipeline file's reader against its documentation: fast.
finforge_test(pipeline_file_tests SOURCES pipeline_file_test.cpp part_viewer_test.cpp LIBS finforge_pipeline)
