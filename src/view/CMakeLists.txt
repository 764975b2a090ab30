# p3view's library: the model of a robot's telemetry as JSON frames, the log replay, the page's
# messages, and the HTTP + WebSocket server (Boost.Beast, header-only from libboost-dev).
find_package(Boost 1.70 REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
p3dx_add_library(view
  SOURCES view_model.cpp view_fleet.cpp page_message.cpp log_replay.cpp map_image.cpp view_server.cpp
  PUBLIC_DEPS p3dx::telemetry p3dx::map
  PRIVATE_DEPS Boost::boost nlohmann_json::nlohmann_json opencv_core p3dx::image
               Threads::Threads)
