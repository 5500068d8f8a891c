# The trainable models (libsvm SVM, Hu templates) and the model file: the nodes, their trainers and the tests.
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(gf_learn STATIC learn.cpp svm_model.cpp template_model.cpp)
target_include_directories(gf_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(gf_learn SYSTEM PUBLIC ${LIBSVM_INCLUDE_DIR})
target_include_directories(gf_learn PRIVATE ${PROJECT_SOURCE_DIR}/core/include)  # gf/files.hpp (header only)
target_link_libraries(gf_learn PUBLIC yaml-cpp ${LIBSVM_LIBRARY} Threads::Threads)
set_target_properties(gf_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_classifiers plugin.cpp finger_count_rule_node.cpp trained_classifier_node.cpp trainers.cpp)
target_link_libraries(gf_classifiers PRIVATE gf_learn)
