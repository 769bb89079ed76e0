# SPDX-License-Identifier: Apache-2.0
# Link setup for the volume renderer's library tests (tests/vulkan_volume_test.cpp): they create
# their own instance/device (validation on): polyvol::vulkan, and polyvol::vk_headless only for
# keep_vulkan_libraries_resident (LSan in the sanitizer tree).
if(TARGET vulkan_volume_test AND TARGET polyvol::vulkan)
  target_link_libraries(vulkan_volume_test PRIVATE polyvol::vulkan polyvol::vk_headless)
endif()
# The quality knobs' tests (tests/vulkan_knobs_test.cpp): the same self-contained caller.
if(TARGET vulkan_knobs_test AND TARGET polyvol::vulkan)
  target_link_libraries(vulkan_knobs_test PRIVATE polyvol::vulkan polyvol::vk_headless)
endif()

# Resource hygiene: 100 context create/destroy cycles on a headless device.
if(TARGET vulkan_lifecycle_test AND TARGET polyvol::vulkan)
  target_link_libraries(vulkan_lifecycle_test PRIVATE polyvol::vulkan polyvol::vk_headless)
endif()
