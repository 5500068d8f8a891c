# The robust plugin (docs/robust.md). Its model code (and the shape features) is a static library the tests use
# directly. Only this plugin links OpenCV's objdetect (the face cascade and HOG) and dnn (HandLandmarks' network).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc objdetect dnn)
add_library(gf_robust_model STATIC skin_bayes.cpp hand_geometry.cpp hand_select.cpp faces.cpp hand_shape_features_node.cpp
            tflite_net.cpp hand_landmarks_node.cpp)
target_include_directories(gf_robust_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gf_robust_model PUBLIC gestureflow_core opencv_core opencv_imgproc opencv_objdetect opencv_dnn gf_binary_ops)
set_target_properties(gf_robust_model PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_robust plugin.cpp face_detect_node.cpp skin_adaptive_node.cpp hand_select_node.cpp
              gesture_smoother_node.cpp)
target_link_libraries(gf_robust PRIVATE gf_robust_model gf_skin_model)
