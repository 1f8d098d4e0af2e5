# media: the files a run writes and the pixels in them, beneath render and report: Image, PNG
# encode/decode (stb + zlib), the one atomic file writer, the manifest of a run's files and the
# render summary. Links no GL, ImGui or libav, so `softik diff`, the report and their tests read
# and write PNGs without the renderer.
file(GLOB _media_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(softik_media STATIC ${_media_sources})
target_include_directories(softik_media PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(softik_media PUBLIC softik_core PRIVATE ZLIB::ZLIB)
