# test_plugins_inference: the inference plugin's parts that need no run. TrialPicture is a
# plugin-internal class, so its source is compiled into the test program (with OpenCV and
# the vision helpers, through selfsim::vision, as the plugin links them).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
selfsim_add_gtest(test_plugins_inference "plugin:inference" ${sources}
                  ${PROJECT_SOURCE_DIR}/plugins/inference/trial_picture.cpp)
target_link_libraries(test_plugins_inference PRIVATE selfsim::vision)
