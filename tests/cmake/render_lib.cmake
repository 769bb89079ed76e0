# Link setup for the volume renderer's library tests (tests/vulkan_volume_test.cpp): they create
# their own instance/device (validation on) and need only polyvol::vulkan.
if(TARGET vulkan_volume_test AND TARGET polyvol::vulkan)
  target_link_libraries(vulkan_volume_test PRIVATE polyvol::vulkan)
endif()
