finforge_test(export_tests SOURCES fin_mesh_test.cpp mesh_files_test.cpp fin_export_test.cpp graded_export_test.cpp
              voxel_export_test.cpp material_stl_test.cpp voxel_levels_test.cpp LIBS finforge_export)
# Runs PrusaSlicer on the exported files.
finforge_test(export_slicer_tests SOURCES slicer_test.cpp LIBS finforge_export LABELS "external")
