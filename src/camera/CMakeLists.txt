# Pinhole cameras, lens undistortion, rigs (rig.yaml) and their capture times.
add_library(pdlvo_camera pinhole_camera.cc undistortion.cc rig.cc)
target_link_libraries(pdlvo_camera PUBLIC pdlvo_geometry pdlvo_image)
