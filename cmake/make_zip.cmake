cmake_minimum_required(VERSION 3.21)
# Packs the add-on package directory PACKAGE (…/genusmap) into the zip ZIP with genusmap/ as its top folder,
# leaving out Python caches. The result installs through Blender's Preferences > Add-ons > Install.
get_filename_component(_parent "${PACKAGE}" DIRECTORY)
get_filename_component(_name "${PACKAGE}" NAME)
file(GLOB_RECURSE _files RELATIVE "${_parent}" "${PACKAGE}/*")
list(FILTER _files EXCLUDE REGEX "__pycache__|\\.pyc$")
file(REMOVE "${ZIP}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${ZIP}" --format=zip ${_files}
                WORKING_DIRECTORY "${_parent}" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "could not write ${ZIP}")
endif()
