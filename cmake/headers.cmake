# Each library exports only its own headers (issue 23, decision 0025).
#
# Includes are written from the repository root ("engine/world.h"), so
# exporting the root would let a target that links only the engine include
# "db/sqlite.h". Instead each target gets a folder of its own under
# build/include/<target>/ holding one symbolic link named after its source
# folder (build/include/fracmap_engine/engine -> <src>/engine), and exports
# that folder. A target then sees the headers of the libraries it links
# (PUBLIC travels with the link) and no others: an include that runs up a
# layer fails to compile ("No such file"). tests/layers/ checks it.
#
# fracmap_export_headers(target folder [PRIVATE] [HEADERS h...])
#   folder   the source folder the includes name (engine, db, studies, ...)
#   PRIVATE  for executables: the folder is the target's own, nothing exports it
#   HEADERS  link only these files of the folder, not the whole folder: two
#            libraries built from one folder (studies/: fracmap::study and
#            fracmap::runner) each expose their own headers. A folder
#            "studies" in two include paths is fine: the compiler tries
#            "studies/x.h" under each.
function(fracmap_export_headers target folder)
  cmake_parse_arguments(H "PRIVATE" "" "HEADERS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  set(src ${PROJECT_SOURCE_DIR}/${folder})
  # A link or folder left by an earlier configure with other arguments.
  file(REMOVE_RECURSE ${root})
  if(H_HEADERS)
    file(MAKE_DIRECTORY ${root}/${folder})
    foreach(header IN LISTS H_HEADERS)
      if(NOT EXISTS ${src}/${header})
        message(FATAL_ERROR "fracmap_export_headers(${target}): ${folder}/${header} does not exist")
      endif()
      file(CREATE_LINK ${src}/${header} ${root}/${folder}/${header} SYMBOLIC)
    endforeach()
  else()
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${src} ${root}/${folder} SYMBOLIC)
  endif()
  if(H_PRIVATE)
    target_include_directories(${target} PRIVATE ${root})
  else()
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      target_include_directories(${target} INTERFACE ${root})
    else()
      target_include_directories(${target} PUBLIC ${root})
    endif()
  endif()
endfunction()
