# footfall_io: format readers and writers. Core plus the format libraries; no TBB.
file(GLOB_RECURSE FOOTFALL_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(footfall_io STATIC ${FOOTFALL_IO_SOURCES})
add_library(footfall::io ALIAS footfall_io)
target_link_libraries(footfall_io PUBLIC footfall_core
                                  PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::libdeflate Imath::Imath
                                          FastFloat::fast_float nlohmann_json::nlohmann_json OpenSSL::Crypto fmt::fmt
                                          PkgConfig::LIBZIP)
footfall_target_settings(footfall_io)
