# Code that more than one plugin uses, as small static libraries that each plugin links (a plugin
# never compiles another plugin's sources). Not part of the SDK: nothing here is installed, and a
# library is only built when a plugin, test or benchmark that links it is.
add_subdirectory(active_testing)
add_subdirectory(gravity_active)
add_subdirectory(molecular)
