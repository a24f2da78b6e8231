didslam_add_test(test_status test_status.cpp)
didslam_add_test(test_jacobians test_jacobians.cpp)
