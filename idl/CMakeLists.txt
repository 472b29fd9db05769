# jig_idl_library(TARGET FILE.idl...): compiles IDL files with fastddsgen at
# build time into one library; generated headers are included as <jig/idl/X.h>.
function(jig_idl_library target)
  set(_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(_gen_dir ${_gen_root}/jig/idl)
  set(_gen_sources)
  foreach(_idl IN LISTS ARGN)
    get_filename_component(_base ${_idl} NAME_WE)
    get_filename_component(_idl_dir ${_idl} DIRECTORY)
    # fastddsgen 2.x loops forever when one include directory is given twice.
    set(_includes -I ${_idl_dir})
    if(NOT _idl_dir STREQUAL "${PROJECT_SOURCE_DIR}/idl")
      list(APPEND _includes -I ${PROJECT_SOURCE_DIR}/idl)
    endif()
    set(_outs ${_gen_dir}/${_base}.cxx ${_gen_dir}/${_base}.h
              ${_gen_dir}/${_base}PubSubTypes.cxx ${_gen_dir}/${_base}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${_outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
      COMMAND ${FASTDDSGEN} -replace -d ${_gen_dir} ${_includes} ${_idl}
      DEPENDS ${_idl}
      COMMENT "fastddsgen ${_base}.idl"
      VERBATIM)
    # The headers too: a file's generated code includes those of the IDL it
    # includes (geometry.idl), which must exist before anything is compiled.
    list(APPEND _gen_sources ${_outs})
  endforeach()
  add_library(${target} ${_gen_sources})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${_gen_root}> PRIVATE ${_gen_dir})
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  target_compile_options(${target} PRIVATE -w)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

find_program(FASTDDSGEN fastddsgen REQUIRED)
# The production wire types: every idl/*.idl.
file(GLOB JIG_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
jig_idl_library(jig_idl ${JIG_IDL_FILES})
add_library(jig::idl ALIAS jig_idl)
