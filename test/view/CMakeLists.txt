find_package(nlohmann_json 3.9 REQUIRED)
p3dx_add_test(view_model_test SOURCES view_model_test.cpp LIBS p3dx::view nlohmann_json::nlohmann_json TIMEOUT 60)
p3dx_add_test(view_page_message_test SOURCES page_message_test.cpp LIBS p3dx::view p3dx::auth TIMEOUT 60)
# The server over loopback TCP, in-process (HTTP errors, the WebSocket stream, a stalled client).
p3dx_add_test(view_server_test SOURCES view_server_test.cpp LIBS p3dx::view TIMEOUT 120)
# The page in headless Chromium (skipped, exit 77, when chromium is not installed).
# replay: p3view --log of a synthetic run; live: the run on udpm inside unshare -n.
foreach(mode replay live)
  add_test(NAME view_browser_${mode}_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:p3view>
                   $<TARGET_FILE:p3dx_fake_run> ${CMAKE_CURRENT_BINARY_DIR} ${mode})
  set_tests_properties(view_browser_${mode}_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
# A goal clicked on the page (Chromium driven over CDP, cdp.py) reaches a real p3dxd serving the
# simulator in real time, on udpm inside unshare -n; the page shows its answers (about 15 s).
# fleet: two daemons on one page, the goal to the one selected by a click on it.
foreach(mode goal fleet)
  add_test(NAME view_browser_${mode}_test
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_goal_test.py $<TARGET_FILE:p3view>
                   $<TARGET_FILE:p3dxd> $<TARGET_FILE:p3cmd> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR} ${mode})
  set_tests_properties(view_browser_${mode}_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
