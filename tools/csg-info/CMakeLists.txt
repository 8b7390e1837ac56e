# csg-info SCENE: mass properties and B-reps of every CSG solid of a scene, as JSON (docs/csg.md).
add_executable(csg-info main.cpp)
target_link_libraries(csg-info PRIVATE csg_brep csg_core engine::core nlohmann_json::nlohmann_json)
# Scenes may hold other geometry types too: build the plugins it loads.
add_dependencies(csg-info engine_plugins)
