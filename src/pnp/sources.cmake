# Metric start's PnP (SPEC §9): input checks and verdict, the planar
# (homography) and non-planar (EPnP) initial poses, and the Levenberg–Marquardt
# refinement on the distorted-pixel reprojection error. Included by
# src/CMakeLists.txt.
target_sources(didslam_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/pnp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/homography_pose.cpp
  ${CMAKE_CURRENT_LIST_DIR}/epnp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pose_refinement.cpp
)
