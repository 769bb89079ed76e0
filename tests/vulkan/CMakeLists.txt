# SPDX-License-Identifier: Apache-2.0
# The volume renderer's library tests (vulkan_*_test.cpp; built only with POLYVOL_VULKAN): they
# create their own instance and device (validation on; support/vulkan_caller.h): polyvol::vulkan,
# and polyvol::vk_headless only for keep_vulkan_libraries_resident (LSan in the sanitizer tree).
# One ctest test per file.
polyvol_gtest(vulkan_volume_test ONE_PROCESS)  # the renderer against ray-marched references
polyvol_gtest(vulkan_knobs_test ONE_PROCESS)   # its quality knobs
polyvol_gtest(vulkan_errors_test ONE_PROCESS)  # its refusals: errors naming the field
foreach(t vulkan_volume_test vulkan_knobs_test vulkan_errors_test)
  target_link_libraries(${t} PRIVATE polyvol::vulkan polyvol::vk_headless)
endforeach()

# Resource hygiene: 100 context create/destroy cycles on a headless device, in a process of its
# own: under ASan it is a LeakSanitizer test, and there it runs with heap poisoning and the
# quarantine off (ENVIRONMENT_MODIFICATION appends to the sanitizer script's ASAN_OPTIONS; LSan,
# UBSan and the stack/global checks stay on).  Poisoning and recycling the shadow of the driver's
# ~0.6 MB shader-compiler buffers was ~45 % of its time (2.1 → 1.2 s per context measured), and
# the heap checks it turns off run on the same context creation in every other Vulkan test of that
# tree, this file's other cases included (the first ctest test below).
polyvol_gtest(vulkan_lifecycle_test NO_TEST)
target_link_libraries(vulkan_lifecycle_test PRIVATE polyvol::vulkan polyvol::vk_headless)
add_test(NAME vulkan_lifecycle_test COMMAND vulkan_lifecycle_test --gtest_filter=-*HundredContexts*)
add_test(NAME vulkan_lifecycle_test_leaks COMMAND vulkan_lifecycle_test --gtest_filter=*HundredContexts*)
set_tests_properties(vulkan_lifecycle_test PROPERTIES TIMEOUT 1800 COST 20)
set_tests_properties(vulkan_lifecycle_test_leaks PROPERTIES TIMEOUT 1800
                     COST ${polyvol_test_cost_vulkan_lifecycle_test})
polyvol_label_tests(vulkan_lifecycle_test vulkan_lifecycle_test_leaks)
if(POLYVOL_SANITIZE MATCHES "address")
  set_tests_properties(vulkan_lifecycle_test_leaks PROPERTIES
                       ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::poison_heap=0:quarantine_size_mb=0")
endif()

# The device bake of the medium table (create_medium / update_medium of a Medium) against
# MediumLut::build; reads the DeviceMedium's image (volumetric_impl.h, src/vulkan).
polyvol_gtest(vulkan_medium_bake_test ONE_PROCESS)
target_link_libraries(vulkan_medium_bake_test PRIVATE polyvol::vulkan polyvol::vk_headless)
target_include_directories(vulkan_medium_bake_test PRIVATE ${PROJECT_SOURCE_DIR}/src/vulkan)
