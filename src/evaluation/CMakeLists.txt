# Trajectories against ground truth: association, Umeyama alignment, APE/RPE.
add_library(pdlvo_evaluation trajectory_association.cc umeyama.cc trajectory_metrics.cc)
target_link_libraries(pdlvo_evaluation PUBLIC pdlvo_geometry)
