# Live tablets (DESIGN §7 "Devices"): HID descriptor parser, pen decoder, and
# the hidapi backend. Optional: PENMIME_TABLET.
add_library(penmime_tablet
  src/hid_descriptor.cpp
  src/pen_decoder.cpp
  src/hidraw_sysfs.cpp
  src/hidapi_layer.cpp
  src/tablet_stream.cpp
)
add_library(penmime::tablet ALIAS penmime_tablet)
target_include_directories(penmime_tablet PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(penmime_tablet PUBLIC penmime_runtime PRIVATE PkgConfig::hidapi Threads::Threads)
set_target_properties(penmime_tablet PROPERTIES POSITION_INDEPENDENT_CODE ON)

# udev only reads rules from /etc, /run and /usr/lib (/lib): with another
# prefix the permission message says where the rule went and to copy it.
set(PENMIME_UDEV_RULES_DIR "lib/udev/rules.d" CACHE STRING
    "Where `cmake --install` puts 70-penmime-tablets.rules (relative to the prefix, or absolute)")
cmake_path(ABSOLUTE_PATH PENMIME_UDEV_RULES_DIR BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}"
           OUTPUT_VARIABLE penmime_udev_rules_path)
target_compile_definitions(penmime_tablet PRIVATE
  PENMIME_UDEV_RULE_PATH="${penmime_udev_rules_path}/70-penmime-tablets.rules")
install(FILES 70-penmime-tablets.rules DESTINATION "${PENMIME_UDEV_RULES_DIR}")
