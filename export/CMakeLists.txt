# Printable meshes: CGAL solids (in fin_mesh.cpp only: it compiles slowly), STL through assimp,
# 3MF through lib3mf (no CMake config: found by hand; its pkg-config adds a -lzip that is not needed).
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
find_package(PNG REQUIRED)  # libpng: the voxel stacks' layers
add_library(finforge_export fin_mesh.cpp mesh_files.cpp fin_export.cpp voxel_export.cpp voxel_levels.cpp
            voxel_part.cpp)
target_include_directories(finforge_export PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${LIB3MF_INCLUDE_DIR})
target_link_libraries(finforge_export PUBLIC finforge_materials PRIVATE CGAL::CGAL assimp::assimp ${LIB3MF_LIBRARY} PNG::PNG)
