# A live input device: the page of `rmpkit live --serve` (its server hands the input over through rmpkit::live).
rmpkit_add_plugin(browser
  SOURCES browser.cpp
  TESTS test_browser.cpp
  LINK_LIBRARIES rmpkit_live)
if(TARGET test_browser)
  target_link_libraries(test_browser PRIVATE rmpkit_live)
endif()
