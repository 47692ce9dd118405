twoview_add_test(NAME test_baseline_cli SOURCES test_baseline_cli.cc LINK twoview_experiments)
twoview_add_test(NAME test_cli_pose SOURCES test_cli_pose.cc LINK twoview_experiments)
twoview_add_test(NAME test_depth_cli SOURCES test_depth_cli.cc LINK twoview_experiments)
twoview_add_test(NAME test_flow_cli SOURCES test_flow_cli.cc LINK twoview_experiments)
