didslam_add_test(test_status test_status.cpp)
