file(GLOB_RECURSE TWOVIEW_BASELINES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(twoview_baselines STATIC ${TWOVIEW_BASELINES_SOURCES})
target_include_directories(twoview_baselines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twoview_baselines PUBLIC twoview_learned twoview_geometry ${OpenCV_LIBS} SQLite::SQLite3 nlohmann_json::nlohmann_json)
