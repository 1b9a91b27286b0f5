# The campaigns (issue #21, docs/testing.md#campaigns): the Panda's closed loop over many seeded random worlds and one
# long run among moving obstacles. rmpkit_campaign runs them at any size (tools/run_campaigns.sh: the issue's);
# rmpkit_campaign_tests runs a small version of each in ctest. They link the collision plugin's test helpers
# (plugins/collision/random_world.hpp, the random worlds shared with its closed-loop tests).
add_library(rmpkit_campaigns STATIC campaign.cpp)
target_include_directories(rmpkit_campaigns PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpkit_campaigns PUBLIC rmpkit_test_support rmpkit_collision_map rmpkit_experiments)

add_executable(rmpkit_campaign campaign_main.cpp)
target_link_libraries(rmpkit_campaign PRIVATE rmpkit_campaigns)
add_dependencies(rmpkit_campaign rmpkit_plugins)

add_executable(rmpkit_campaign_tests test_campaign.cpp)
target_link_libraries(rmpkit_campaign_tests PRIVATE rmpkit_test_main rmpkit_campaigns)
add_dependencies(rmpkit_campaign_tests rmpkit_plugins)
catch_discover_tests(rmpkit_campaign_tests TEST_PREFIX "campaign: " EXTRA_ARGS --warn NoTests)
