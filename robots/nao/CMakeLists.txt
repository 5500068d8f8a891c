find_package(Bullet REQUIRED)
# The model file is compiled in (a user's NaoBullet needs no data file); `model:` can name another one.
set(GF_NAO_YAML ${CMAKE_CURRENT_SOURCE_DIR}/nao_v5.yaml)
set(GF_NAO_YAML_CPP ${CMAKE_CURRENT_BINARY_DIR}/nao_v5_yaml.cpp)
add_custom_command(OUTPUT ${GF_NAO_YAML_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${GF_NAO_YAML} -DOUT=${GF_NAO_YAML_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_yaml.cmake
  DEPENDS ${GF_NAO_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/embed_yaml.cmake
  COMMENT "Embedding robots/nao/nao_v5.yaml")

# The simulation, gait and motion engine: a static library shared by the plugin, the tests, the sweep and the benchmark.
add_library(gf_nao_sim STATIC nao_model.cpp nao_sim.cpp nao_gait.cpp nao_motion.cpp nao_view.cpp nao_sweep.cpp ${GF_NAO_YAML_CPP})
target_include_directories(gf_nao_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/robots/common)
target_include_directories(gf_nao_sim SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(gf_nao_sim PUBLIC gf_scene_render ${BULLET_LIBRARIES} ${OpenCV_LIBS} yaml-cpp)
set_target_properties(gf_nao_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The robustness sweep: `gestureflow nao-sweep` runs it (an external command found beside the gestureflow binary).
add_executable(gestureflow-nao-sweep nao_sweep_main.cpp)
target_link_libraries(gestureflow-nao-sweep PRIVATE gf_nao_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS gestureflow-nao-sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

gf_add_plugin(gf_nao plugin.cpp nao_bullet_node.cpp)
target_link_libraries(gf_nao PRIVATE gf_nao_sim)
