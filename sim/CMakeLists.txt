# raydar_sim: the shared plain types (time, poses, measurements), the continuous-time trajectory,
# seeded randomness, the TUM reader/writer and the scenario config (with presets compiled in).
# Everything else depends on it.
raydar_module(raydar_sim ${CMAKE_CURRENT_SOURCE_DIR} Eigen3::Eigen yaml-cpp)

file(GLOB_RECURSE preset_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/presets/*.yaml)
set(presets_cpp ${PROJECT_BINARY_DIR}/generated/presets.cpp)
add_custom_command(OUTPUT ${presets_cpp}
  COMMAND ${CMAKE_COMMAND} -DPRESET_DIR=${PROJECT_SOURCE_DIR}/scenarios/presets -DOUT=${presets_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  DEPENDS ${preset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake
  COMMENT "Embedding scenario presets")
target_sources(raydar_sim PRIVATE ${presets_cpp})
