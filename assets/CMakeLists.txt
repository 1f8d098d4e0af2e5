# Every file under assets/ (but this one) and scenes/default.toml, embedded in the binary so that
# softik does not depend on its working directory.
file(GLOB_RECURSE _asset_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(FILTER _asset_files EXCLUDE REGEX "/(CMakeLists\\.txt|assets\\.hpp|assets\\.cpp)$")
list(APPEND _asset_files ${CMAKE_SOURCE_DIR}/scenes/default.toml)
softik_embed(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp BASE ${CMAKE_SOURCE_DIR} FILES ${_asset_files})
add_library(softik_assets STATIC assets.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
target_include_directories(softik_assets PUBLIC ${CMAKE_SOURCE_DIR})
