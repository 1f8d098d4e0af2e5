# report: summaries' formatters (CSV/JSON), checks, HTML reports, image diff. Links no GL: images
# and files come from softik_media, plots from softik_render_cpu (the figure generator, no GL).
file(GLOB _report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_report STATIC ${_report_sources})
target_include_directories(softik_report PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(softik_report PUBLIC softik_media softik_render_cpu softik_core softik_assets
  nlohmann_json::nlohmann_json)
