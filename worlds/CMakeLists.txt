# raydar_worlds: procedural mine / forest / car park → triangle mesh + materials + route.
raydar_module(raydar_worlds ${CMAKE_CURRENT_SOURCE_DIR} raydar_sim)
