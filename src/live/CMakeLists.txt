facies_add_library(NAME live
  SOURCES
    live_messages.cc
    live_session.cc
    live_stream.cc
    livelink_mapping.cc
    livelink_packet.cc
    livelink_take.cc
    udp.cc
    vmc_sender.cc
    websocket_server.cc
  PUBLIC_DEPS facies::core facies::rig facies::anim facies::speech
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json Boost::headers
    PkgConfig::LIBLO Threads::Threads)
# Boost.Beast is most of the module's compile time: its one file compiles on its own, beside
# the rest, so that the two cores share the work and an edit elsewhere does not recompile it.
set_source_files_properties(websocket_server.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
